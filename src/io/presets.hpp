// The study's settings S-1 … S-n (MODEL.md §9) as TOML, compiled in from presets/*.toml.
#pragma once

#include <string>
#include <vector>

namespace sedonset {

struct Preset {
  std::string name;
  std::string toml;
};

const std::vector<Preset>& presets();

/// The preset of that name, or nullptr.
inline const Preset* find_preset(const std::string& name) {
  for (const Preset& p : presets())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace sedonset
