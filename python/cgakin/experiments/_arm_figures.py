"""Drawing the arm and the construction of section 8 / 10 in 3D (matplotlib).

Coordinates: the arm's base frame of Arm5 (y up); the plots put y on matplotlib's vertical
axis (x, z, y -> plot x, y, z) so the arm stands up, in millimetres, with equal aspect.
"""
from __future__ import annotations

import numpy as np

from ._plot import pyplot

MM = 1000.0


def _xyz(P):
    """Points (N,3) arm frame -> plot coordinates (x, z, y) in mm."""
    P = np.atleast_2d(np.asarray(P, float)) * MM
    return P[:, 0], P[:, 2], P[:, 1]


def axes3d(fig, pos=111, title=""):
    ax = fig.add_subplot(pos, projection="3d")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_zlabel("y, up (mm)")
    ax.set_title(title, fontsize=10)
    return ax


def arm_points(arm, q):
    """Base, column top, p0, p1, p2, p_t (6,3): the arm's joint points (Arm5.joint_points)."""
    J = np.asarray(arm.joint_points(q), float)
    col = np.array([0.0, J[0, 1], 0.0])
    return np.vstack([np.zeros(3), col, J])


def draw_arm(ax, arm, q, color="tab:blue", alpha=1.0, label=None, lw=3.0):
    P = arm_points(arm, q)
    ax.plot(*_xyz(P), "-o", color=color, alpha=alpha, lw=lw, ms=4, label=label)


def draw_line(ax, P, *args, **kw):
    ax.plot(*_xyz(P), *args, **kw)


def draw_points(ax, P, *args, **kw):
    x, y, z = _xyz(P)
    ax.scatter(x, y, z, *args, **kw)


def draw_circle(ax, center, normal, radius, n=60, **kw):
    n_ = np.asarray(normal, float) / np.linalg.norm(normal)
    a = np.cross(n_, [1.0, 0, 0]) if abs(n_[0]) < 0.9 else np.cross(n_, [0, 1.0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(n_, a)
    t = np.linspace(0, 2 * np.pi, n)
    P = np.asarray(center, float) + radius * (np.outer(np.cos(t), a) + np.outer(np.sin(t), b))
    ax.plot(*_xyz(P), **kw)


def draw_sphere(ax, center, radius, color="tab:gray", alpha=0.15, n=16):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 2 * n), np.linspace(0, np.pi, n))
    c = np.asarray(center, float)
    X = c[0] + radius * np.cos(u) * np.sin(v)
    Y = c[1] + radius * np.cos(v)
    Z = c[2] + radius * np.sin(u) * np.sin(v)
    ax.plot_wireframe(X * MM, Z * MM, Y * MM, color=color, alpha=alpha, lw=0.5)


def draw_plane(ax, point, u, v, size, color="tab:gray", alpha=0.15):
    """A square patch of the plane through point spanned by unit u, v, half size `size` (m)."""
    s = np.linspace(-size, size, 2)
    a, b = np.meshgrid(s, s)
    P = np.asarray(point, float)[None, None] + a[..., None] * np.asarray(u) + b[..., None] * np.asarray(v)
    ax.plot_surface(P[..., 0] * MM, P[..., 2] * MM, P[..., 1] * MM, color=color, alpha=alpha, lw=0)


def draw_box(ax, corners, **kw):
    """The 12 edges of a box from its 8 corners (in cgakin.sim.grasp_sim.box_corners order)."""
    C = np.asarray(corners, float)
    for i in range(8):
        for bit in (1, 2, 4):
            j = i ^ bit
            if j > i:
                ax.plot(*_xyz(C[[i, j]]), **kw)


def equal_aspect(ax, points):
    """Equal scale on the three axes around the points (N,3) arm frame."""
    x, y, z = _xyz(points)
    P = np.c_[x, y, z]
    lo, hi = np.nanmin(P, 0), np.nanmax(P, 0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 * 1.05
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def figure(w=11, h=5.5):
    plt = pyplot()
    return plt, plt.figure(figsize=(w, h))


def path_panels(plt, fig, x, error_mm, q, *, xlabel, ylabel, title, path):
    """The right-hand panels of a section 8 task figure, then save it to ``path`` (PNG) and close it.

    Above: ``error_mm`` (N,) the path's error against the true geometry (mm) over ``x`` (N,),
    with ``ylabel`` and ``title``; below: the five joint angles of ``q`` (N,5) rad, in degrees,
    over ``x`` labelled ``xlabel``.
    """
    ax2 = fig.add_subplot(222)
    ax2.plot(x, error_mm, "o-", ms=3)
    ax2.set_ylabel(ylabel)
    ax2.set_title(title, fontsize=10)
    ax2.grid(alpha=0.3)
    ax3 = fig.add_subplot(224)
    for j in range(5):
        ax3.plot(x, np.degrees(q[:, j]), label=f"θ{j + 1}")
    ax3.set_xlabel(xlabel)
    ax3.set_ylabel("joint angle (deg)")
    ax3.legend(fontsize=7, ncol=5)
    ax3.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
