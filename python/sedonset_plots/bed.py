"""A 2D bed from its final.xyz, and the movie of a run's trajectory.xyz."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402


def read_xyz(path):
    """The last frame of an extended XYZ file: header dict and rows as dicts."""
    with open(path) as f:
        lines = f.read().splitlines()
    n = int(lines[0])
    header = {}
    import shlex
    for tok in shlex.split(lines[1]):
        if "=" in tok:
            k, v = tok.split("=", 1)
            header[k] = v
    props = header["Properties"].split(":")
    cols = []
    for k in range(0, len(props), 3):
        cols += [props[k]] * int(props[k + 2]) if int(props[k + 2]) > 1 else [props[k]]
    rows = []
    for line in lines[2:2 + n]:
        vals = line.split()
        rows.append(vals)
    return header, props, rows


def plot_bed(xyz, stem):
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    header, props, rows = read_xyz(xyz)
    names = [props[k] for k in range(0, len(props), 3)]
    widths = [int(props[k + 2]) for k in range(0, len(props), 3)]
    idx, at = {}, 0
    for name, w in zip(names, widths):
        idx[name] = at
        at += w
    lx = float(header["Lattice"].split()[0])
    n_asp = int(header.get("asperities", "0"))
    fig, ax = plt.subplots(figsize=(8, 5))
    patches, colours = [], []
    for r in rows:
        x, z, d = float(r[idx["pos"]]), float(r[idx["pos"] + 2]), float(r[idx["diameter"]])
        large = r[idx["size_class"]] == "large"
        if n_asp:
            th = float(r[idx["orientation"]])
            a, da = float(header["asperity_ring"]) * d, float(header["asperity_diameter"]) * d
            for k in range(n_asp):
                t = th + 2 * np.pi * k / n_asp
                for shift in (-lx, 0.0, lx):  # periodic images near the edges
                    cx = x + shift + a * np.cos(t)
                    if -da < cx < lx + da:
                        patches.append(Circle((cx, z + a * np.sin(t)), da / 2))
                        colours.append("C1" if large else "C0")
        else:
            patches.append(Circle((x, z), d / 2))
            colours.append("C1" if large else "C0")
    ax.add_collection(PatchCollection(patches, facecolor=colours, edgecolor="k", linewidth=0.3, alpha=0.85))
    top = max(float(r[idx["pos"] + 2]) for r in rows) + 1.5
    ax.set_xlim(0, lx)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_xlabel("x (D)")
    ax.set_ylabel("z (D)")
    title = f"{len(rows)} grains, t = {float(header.get('Time', 0)):.4g} t0"
    if n_asp:
        title += f", asperity clusters n = {n_asp}"
    ax.set_title(title)
    for ext in ("png", "svg"):
        path = f"{stem}.{ext}"
        fig.savefig(path + ".part", format=ext, dpi=150, bbox_inches="tight")
        os.replace(path + ".part", path)


def read_frames(path):
    """Every frame of an extended XYZ file (trajectory.xyz): a list of (time, columns),
    columns a dict of numpy arrays by property name (pos, velo, diameter, u_fluid, ...)."""
    import shlex
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    at = 0
    while at < len(lines) and lines[at].strip():
        n = int(lines[at])
        header = dict(tok.split("=", 1) for tok in shlex.split(lines[at + 1]) if "=" in tok)
        props = header["Properties"].split(":")
        rows = [ln.split() for ln in lines[at + 2:at + 2 + n]]
        cols, c = {}, 0
        for k in range(0, len(props), 3):
            name, kind, width = props[k], props[k + 1], int(props[k + 2])
            vals = [r[c:c + width] for r in rows]
            cols[name] = np.array(vals, dtype=float if kind in ("R", "I") else object)
            if width == 1:
                cols[name] = cols[name][:, 0]
            c += width
        frames.append((float(header.get("Time", 0)), cols, header))
        at += 2 + n
    return frames


def plot_movie(run_dir, strip_frames=4):
    """A side view of the bed over time from RUN/trajectory.xyz: grains (x, z) coloured
    by speed, and beside it the fluid speed at each grain against its height. Writes
    movie.mp4 when ffmpeg is there (matplotlib's FFMpegWriter), else movie.gif, and
    movie-strip.png: strip_frames frames side by side, for a page."""
    from matplotlib import animation
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    frames = read_frames(os.path.join(run_dir, "trajectory.xyz"))
    if not frames:
        raise SystemExit(f"{run_dir}/trajectory.xyz holds no frame (run with output.trajectory_interval > 0)")
    lx = float(frames[0][2]["Lattice"].split()[0])
    speeds = np.concatenate([np.linalg.norm(c["velo"], axis=1) for _, c, _ in frames])
    vmax = max(float(np.percentile(speeds, 99)), 1e-12)
    top = max(float((c["pos"][:, 2] + c["diameter"]).max()) for _, c, _ in frames) + 0.5
    umax = max(float(c["u_fluid"].max()) for _, c, _ in frames) * 1.05 + 1e-12
    cmap = plt.cm.viridis

    def draw(ax_bed, ax_u, frame):
        t, c, _ = frame
        ax_bed.clear()
        ax_u.clear()
        v = np.linalg.norm(c["velo"], axis=1)
        patches, colours = [], []
        for x, z, d, s in zip(c["pos"][:, 0], c["pos"][:, 2], c["diameter"], v):
            for shift in (-lx, 0.0, lx):  # periodic images at the edges
                if -d < x + shift < lx + d:
                    patches.append(Circle((x + shift, z), d / 2))
                    colours.append(cmap(min(s / vmax, 1.0)))
        ax_bed.add_collection(PatchCollection(patches, facecolor=colours, edgecolor="k", linewidth=0.2))
        ax_bed.set_xlim(0, lx)
        ax_bed.set_ylim(0, top)
        ax_bed.set_aspect("equal")
        ax_bed.set_xlabel("x (D)")
        ax_bed.set_ylabel("z (D)")
        ax_bed.set_title(f"t = {t:.4g} t0", fontsize=9)
        ax_u.scatter(c["u_fluid"], c["pos"][:, 2], s=4, c="C0")
        ax_u.set_xlim(0, umax)
        ax_u.set_ylim(0, top)
        ax_u.set_xlabel("fluid v0 f(φ) (sqrt(g'D))", fontsize=8)
        ax_u.tick_params(labelleft=False, labelsize=7)

    def layout(n):
        fig = plt.figure(figsize=(4.2 * n, 3.6))
        grid = fig.add_gridspec(1, 2 * n, width_ratios=[3, 1] * n, wspace=0.08)
        axes = [(fig.add_subplot(grid[0, 2 * k]), fig.add_subplot(grid[0, 2 * k + 1])) for k in range(n)]
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
        fig.colorbar(sm, ax=[a for pair in axes for a in pair], fraction=0.02, pad=0.01,
                     label="grain speed (sqrt(g'D))")
        return fig, axes

    # The strip: strip_frames frames evenly spread over the run.
    n = min(strip_frames, len(frames))
    picks = np.linspace(0, len(frames) - 1, n).round().astype(int)
    fig, axes = layout(n)
    for j, ((ax_bed, ax_u), k) in enumerate(zip(axes, picks)):
        draw(ax_bed, ax_u, frames[k])
        if j > 0:
            ax_bed.set_ylabel("")
    strip = os.path.join(run_dir, "movie-strip.png")
    fig.savefig(strip + ".part", format="png", dpi=110, bbox_inches="tight")
    os.replace(strip + ".part", strip)
    plt.close(fig)

    fig, axes = layout(1)
    ax_bed, ax_u = axes[0]
    anim = animation.FuncAnimation(fig, lambda k: draw(ax_bed, ax_u, frames[k]), frames=len(frames))
    if animation.writers.is_available("ffmpeg"):
        ext, writer = "mp4", animation.FFMpegWriter(fps=10)
    else:
        ext, writer = "gif", animation.PillowWriter(fps=10)
    path = os.path.join(run_dir, f"movie.{ext}")
    part = os.path.join(run_dir, f"movie.part.{ext}")  # the writer picks its format by the name
    anim.save(part, writer=writer, dpi=90)
    os.replace(part, path)
    plt.close(fig)
    print(path)
    print(strip)
