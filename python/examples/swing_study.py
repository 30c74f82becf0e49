"""How fast can the arm swing without the tip vibration exceeding LIMIT? A sweep of the paper's
extend stroke over supply pressure and needle opening (both meter-out needles alike), drawn
as maps into docs/figures/ and answered on stdout.

    python python/examples/swing_study.py
"""

from pathlib import Path

import numpy as np
import pandas as pd

import flexarm
from flexarm.metrics import settling_time

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures"
#: Largest admissible residual tip vibration, m.
LIMIT = 0.050
PRESSURES = [2.5e5, 3.1e5, 4.0e5, 5.0e5, 6.0e5]      # Pa abs
NEEDLES = [1.5e-6, 2.0e-6, 3.0e-6, 4.5e-6, 6.0e-6]    # m2, Cd*A of each meter-out needle
#: The paper's experiment cut to its extend stroke: the valve opens at t = 0 and stays open.
SCENARIO = (ROOT / "scenarios" / "paper.toml").read_text().replace(
    "[[0.0, 1.0], [1.5, 0.0], [3.0, -1.0], [4.5, 0.0]]", "[[0.0, 1.0]]")
STOP = 1.5


def vibration(run: pd.DataFrame) -> float:
    """Peak |tip.deflection - its mean| once base.angle has settled (within 2 % of the
    swing): the vibration left when the swing is over, m."""
    tip = run["arm.tip.deflection"]
    after = tip[tip.index >= settling_time(run)]
    return float((after - after.mean()).abs().max())


def grid() -> pd.DataFrame:
    """Every pressure with every needle opening, both needles set alike."""
    p, a = np.meshgrid(PRESSURES, NEEDLES, indexing="ij")
    return pd.DataFrame({"actuator.supply.pressure": p.ravel(),
                         "actuator.needle1.effectiveArea": a.ravel(),
                         "actuator.needle2.effectiveArea": a.ravel()})


def main():
    assert "[[0.0, 1.0]]" in SCENARIO
    study = flexarm.sweep(grid(), {"stroke_time": "stroke_time", "tip_peak": "tip_peak",
                                   "vibration": vibration}, scenario=SCENARIO, stop_time=STOP)
    assert study["error"].isna().all(), study["error"].dropna()
    x, y = "actuator.supply.pressure", "actuator.needle1.effectiveArea"
    FIGURES.mkdir(parents=True, exist_ok=True)
    flexarm.plot_map(study, x, y, "vibration", FIGURES / "swing_vibration.png", scale=1e3,
                     label="residual tip vibration [mm]", limit=LIMIT * 1e3)
    flexarm.plot_map(study, x, y, "stroke_time", FIGURES / "swing_stroke_time.png",
                     label="stroke time (90 % of the swing) [s]", cmap="viridis_r")
    table = study.drop(columns=["actuator.needle2.effectiveArea", "error"])
    print(table.to_string(index=False, float_format="%.4g"))
    ok = study[study["vibration"] <= LIMIT]
    best = ok.loc[ok["stroke_time"].idxmin()]
    print(f"fastest stroke with vibration <= {LIMIT * 1e3:.0f} mm: {best['stroke_time']:.3f} s "
          f"at {best[x]:.3g} Pa, needles {best[y]:.3g} m2 (vibration {best['vibration'] * 1e3:.1f} mm)")


if __name__ == "__main__":
    main()
