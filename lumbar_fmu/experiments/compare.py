"""Seat comparison: the same occupant and floor pulse on each seat (the monolithic coupled solve),
tabulated and plotted. What a seat designer looks at first: how the seat choice changes the
T12/L1 load, the fracture risk, DRIz and the stroke used."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..model.occupant import DEFAULT_ACTIVATION
from ..parameters.constants import GRAVITY
from .pulses import Pulse
from .seated import RunResult, run


@dataclass
class SeatComparison:
    pulse: str
    subject: str
    activation: str
    results: dict  # seat -> RunResult

    def rows(self) -> list[dict]:
        """One row per seat: the T12/L1 peak, risk, DRIz, lumbar load and the seat's stroke."""
        out = []
        for seat, r in self.results.items():
            j = r.to_json()
            s = j["seat"]
            out.append({"seat": seat, "T12L1_Fz_peak_N": r.t12l1_peak, "t_peak_ms": j["peak"]["T12L1"]["t_Fz"] * 1e3,
                        "risk_T12L1": r.risk_t12l1, "DRIz": r.driz, "lumbar_load_peak_N": r.lumbar_load_peak,
                        "faa_25_562_pass": j["faa_25_562_lumbar"]["pass"],
                        "stroke_used_m": s.get("stroke_used_m", 0.0),
                        "energy_absorbed_J": s.get("energy_absorbed_J", 0.0),
                        "max_seat_compression_m": s.get("max_compression_m", 0.0),
                        "bottomed": s.get("bottomed", False),
                        "pan_az_peak_g": s["pan_az_peak_mps2"] / GRAVITY})
        return out

    def to_json(self) -> dict:
        """The comparison's JSON form (``lumbar-fmu compare-seats --json``)."""
        first = next(iter(self.results.values()))
        return {"pulse": first.pulse.describe(), "subject": self.subject, "activation": self.activation,
                "seats": self.rows()}

    def plot(self, path: "str | Path") -> Path:
        """Histories and bars per seat, saved to ``path`` (PNG); returns the path."""
        from ..analysis.plotting import plot_seat_comparison

        return plot_seat_comparison(self, path)


def compare_seats(pulse: "str | Pulse" = "faa-27.562-b1", subject: "str | int" = "M50",
                  activation: object = DEFAULT_ACTIVATION, *,
                  seats: tuple = ("rigid", "cushion", "stroking", "suspension"),
                  seat_params: dict | None = None, **kw) -> SeatComparison:
    """Run ``pulse`` on the floor under each of ``seats``; ``seat_params`` maps a seat to its
    parameter overrides. The pulse drives the floor (for the rigid seat the floor is the pan)."""
    seat_params = seat_params or {}
    results: dict[str, RunResult] = {}
    for s in seats:
        results[s] = run(pulse, subject, activation, seat=s, seat_params=seat_params.get(s), **kw)
    first = next(iter(results.values()))
    return SeatComparison(first.pulse.name, first.subject, first.activation, results)
