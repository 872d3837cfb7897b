"""The writer of ``ankleopt simulate``: time series, resolved design, summary, figure.

It consumes a :class:`~ankleopt.simulation.SimulationResult`; it computes nothing.
"""

from __future__ import annotations

from pathlib import Path

from ankleopt.design_file import design_to_dict
from ankleopt.io.atomic import write_columns_csv, write_json
from ankleopt.report.plots.common import save_figure
from ankleopt.report.plots.mechanism import (
    animate_mechanism,
    plot_mechanism_instants,
    plot_transmission,
)
from ankleopt.report.plots.simulation import plot_actuator
from ankleopt.simulation import SimulationResult


def write_simulation(result: SimulationResult, out_dir: str | Path, *,
                     command: str = "") -> list[Path]:
    """Write ``timeseries.csv``, ``resolved_design.json``, ``summary.json``,
    ``actuator.png/.svg``, ``mechanism.png/.svg`` (the mechanism to scale at heel strike,
    mid-stance, the peak ankle moment and toe-off), ``transmission.png/.svg`` (transmission
    angle and d(ankle angle)/d(stroke) over the cycle) and ``mechanism.gif`` (the mechanism
    over the gait cycle) into ``out_dir``; return the paths."""
    r = result
    out_dir = Path(out_dir)
    paths = [write_columns_csv(out_dir / "timeseries.csv", r.timeseries())]
    resolved = design_to_dict(r.design, inertia=r.inertia)
    resolved["resolved"] = {
        "body_mass_kg": r.body_mass,
        "body_mass_source": ("[subject] body_mass_kg" if r.design.body_mass is not None
                             else r.gait.body_mass_source),
        "height_m": r.height,
        "thigh_length_m": r.segments.thigh_length,
        "shank_length_m": r.segments.shank_length,
        "segments_source": r.segments.source,
        "gait_source": r.gait.source,
        "gait_period_s": r.gait.period,
        "gait_samples": int(r.gait.time.size),
        "cutoff_frequency_Hz": r.gait.cutoff_frequency,
        "toe_off_fraction": r.gait.toe_off_fraction,
        "gait_notes": list(r.gait.notes),
        "spring_free_lengths_m": [s.free_length for s in r.springs],
        "stroke_profile": r.stroke.kind,
        "command": command,
    }
    paths.append(write_json(out_dir / "resolved_design.json", resolved))
    summary = r.summary()
    summary["command"] = command
    paths.append(write_json(out_dir / "summary.json", summary))
    paths += save_figure(plot_actuator(r), out_dir, "actuator")
    paths += save_figure(plot_mechanism_instants(r), out_dir, "mechanism")
    paths += save_figure(plot_transmission(r), out_dir, "transmission")
    paths.append(animate_mechanism([r], ["this design"], out_dir / "mechanism.gif"))
    return paths


def simulation_text(result: SimulationResult) -> str:
    """The console summary of one simulation, with its warnings."""
    s = result.summary()
    text = (f"simulate ({s['load_mode']} mode, {len(result.springs)} spring(s)): peak |actuator "
            f"force| {s['peak_abs_actuator_force_N']:.1f} N, peak actuator power "
            f"{s['peak_actuator_power_W']:.1f} W, electrical energy per stride "
            f"{s['electrical_energy_per_stride_J']:.2f} J, RMS current "
            f"{s['rms_motor_current_A']:.2f} A")
    for warning in result.warnings():
        text += f"\nWARNING ({warning.name}) {warning.message}"
    if s["stroke_clipped_fraction"] > 0:
        text += f"\nWARNING stroke profile clipped: {s['stroke_clipping_note']}"
    text += "".join(f"\nnote (gait data): {note}" for note in s.get("notes", []))
    return text


__all__ = ["simulation_text", "write_simulation"]
