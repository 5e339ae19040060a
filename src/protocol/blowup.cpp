#include "protocol/blowup.hpp"

#include <fmt/format.h>

namespace sedonset {

template <int D>
std::string blowup_message(const Engine<D>& e, double limit, double target, std::string_view extra) {
  const auto c = e.deepest_contact();
  const NormalLaw& law = e.params().normal;
  std::string where;
  std::string raise = "raise contact.stiffness (or set it to \"auto\") or run.steps_per_collision";
  if (c.found) {
    const double e_n = NormalLaw::restitution_from_gamma(law.stiffness, law.gamma);
    const double need = NormalLaw::stiffness_for_overlap(e_n, target, c.impact_speed, c.m_ij, c.d_c);
    where = fmt::format(" between {} meeting at about {:.3g} sqrt(g'D)",
                        c.floor ? "a grain and the floor" : "two grains", c.impact_speed);
    raise = fmt::format(
        "at K = {:g} such an impact needs K ≥ {:.3g} to overlap at most {:g}: raise contact.stiffness (or set it to "
        "\"auto\")",
        law.stiffness, need, target);
  }
  return fmt::format(
      "numerical blow-up at t = {:.6g}: an overlap of {:.3g} of a diameter{} exceeds {:.3g}; the fastest grain moves "
      "at {:.3g} sqrt(g'D) ({}{}{})",
      e.time(), e.max_overlap(), where, limit, e.max_speed(), raise, extra.empty() ? "" : ", or ", extra);
}

template std::string blowup_message<2>(const Engine<2>&, double, double, std::string_view);
template std::string blowup_message<3>(const Engine<3>&, double, double, std::string_view);

}  // namespace sedonset
