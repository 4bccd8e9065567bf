"""Solve Betts' Space Shuttle maximum cross-range problem from Python and
plot the optimum: altitude, speed and bank against time, and the ground
track. Writes shuttle.png (or the path given).
    usage: python3 examples/plot_solution.py [OUT.png]   (from the repository root)
Needs the hgvopt package (PYTHONPATH=PREFIX/lib/python3/dist-packages after
cmake --install) and Debian's python3-matplotlib."""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import hgvopt

out = sys.argv[1] if len(sys.argv) > 1 else "shuttle.png"
sol = hgvopt.solve("problems/shuttle-max-crossrange.ini")
tr, final = sol.trajectory, sol.summary["final"]

fig, ax = plt.subplots(2, 2, figsize=(10, 7))
t = tr["time_s"]
ax[0, 0].plot(t, tr["altitude_m"] / 1e3)
ax[0, 0].set(xlabel="time [s]", ylabel="altitude [km]")
ax[0, 1].plot(t, tr["velocity_m_s"] / 1e3)
ax[0, 1].set(xlabel="time [s]", ylabel="speed [km/s]")
ax[1, 0].plot(t, tr["bank_deg"], label="bank [deg]")
ax[1, 0].plot(t, tr["angle_of_attack_deg"], label="angle of attack [deg]")
ax[1, 0].set(xlabel="time [s]", ylabel="control [deg]")
ax[1, 0].legend()
ax[1, 1].plot(tr["longitude_deg"], tr["latitude_deg"])
ax[1, 1].set(xlabel="longitude [deg]", ylabel="latitude [deg]")
fig.suptitle(f"{sol.summary['problem']}: latitude {final['latitude_deg']:.4f} deg at "
             f"t = {final['time_s']:.2f} s")
for a in ax.flat:
    a.grid(True)
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}: final latitude {final['latitude_deg']:.4f} deg")
