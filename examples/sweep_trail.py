"""Sweep 400 trails x 500 speeds of the benchmark bicycle and plot where it is self-stable."""
import numpy as np
import matplotlib.pyplot as plt
from bikegen import whipple

p = {k: np.full((400, 1), v) for k, v in whipple.benchmark_parameters().items()}
p["c"] = np.linspace(-0.05, 0.25, 400)[:, None]            # trail, m
v = np.linspace(0.0, 10.0, 500)[None, :]                     # speed, m/s
stable = whipple.is_stable(p, v)                             # (400, 500) bool
plt.pcolormesh(v[0], p["c"][:, 0], stable, shading="auto", cmap="Greens")
plt.xlabel("speed v [m/s]"); plt.ylabel("trail c [m]"); plt.title("self-stable (green)")
plt.savefig("sweep_trail.png", dpi=120)
