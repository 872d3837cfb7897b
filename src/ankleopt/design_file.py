"""The design file: everything a run uses, as versioned TOML (``schema_version = 1``).

A design file has one section per stage of the pipeline. Keys carry their unit
(``link1_length_m`` or ``link1_length_mm``; ``theta1_rad`` or ``theta1_deg``); see
``docs/example_design.toml`` for every key with its unit and default.

Each parameter is declared once, below, in its section's table: the SI key (its suffix is the
unit), the dataclass field it sets when that is not the key without its unit, and its range.
Defaults are the dataclasses' own (``Design()``: e.g. the motor's are
``Motor.maxon_ec_4pole_30_200w_36v()``'s). The pydantic schema, :func:`design_from_dict` and
:func:`design_to_dict` all follow from these tables (:mod:`ankleopt.io.toml`).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field

from ankleopt.drive import BallScrew, Drive, Motor, Reduction
from ankleopt.errors import DesignError
from ankleopt.geometry import AssemblyBranch, LinkageGeometry
from ankleopt.inertia import BodyInertia, ChainInertia, LegSegments
from ankleopt.io.toml import (
    Param,
    Table,
    build,
    file_model,
    read_tables,
    read_toml,
    section_model,
    table_arguments,
    table_values,
    validate_section,
    write_tables,
)
from ankleopt.simulation import Design, GaitSource, StrokeSpec
from ankleopt.springs import Spring

SCHEMA_VERSION = 1

# --- the sections, one declaration per parameter (file order) -------------------------------

#: ``[geometry]``: the linkage; defaults: the seed's Table 1 (:class:`LinkageGeometry`).
GEOMETRY = Table("geometry", LinkageGeometry, (
    Param("link1_length_m", gt=0),
    Param("link2_length_m", gt=0),
    Param("link3_length_m", gt=0),
    Param("link4_length_m", gt=0),
    Param("theta1_rad", ge=-7.0, le=7.0),
    Param("theta3_foot_rad", ge=-3.2, le=3.2),
    Param("stroke_min_m", gt=0),
    Param("stroke_max_m", gt=0),
    Param("mechanism_offset_m", ge=0),
), tables=(
    # [geometry.branch]: the assembly branch (AssemblyBranch; the seed's: both clockwise)
    Table("branch", AssemblyBranch, (Param("oap_clockwise"), Param("obp_clockwise"))),
))

#: ``[subject]``: default (``None``) the gait data's (subject01: 72.6 kg, 1.8034 m).
SUBJECT = Table("subject", Design, at="", params=(
    Param("body_mass_kg", ge=10, le=300),
    Param("height_m", ge=0.5, le=2.5),
))

#: ``[segments]``: thigh and shank; absent = Winter's fractions of the height.
SEGMENTS = Table("segments", LegSegments, kind="optional", fixed={"source": "design file"},
                 params=(
    Param("thigh_length_m", ge=0.05, le=1.5),
    Param("shank_length_m", ge=0.05, le=1.5),
))

#: ``[inertia.<body>]``: replaces that body's defaults (``ChainInertia.default``).
INERTIA = Table("inertia", BodyInertia, at="inertia_overrides", kind="named",
                names=ChainInertia.BODIES, params=(
    Param("mass_kg", ge=0, le=100),
    Param(("com_x_m", "com_y_m"), "com", ge=-1, le=1),
    Param("inertia_kg_m2", ge=0, le=10),
    Param("source", default="design file"),
))

#: ``[gait]``: default the bundled subject01 right cycle. Paths relative to the file. The
#: options are :func:`ankleopt.gait.load_gait`'s and ``ankleopt gait``'s; ``body_mass_kg``
#: and ``height_m`` are the data's subject (default: what the files state, else
#: ``[subject]``'s); ``cycle = "all"`` is for commands that use every cycle.
GAIT = Table("gait", GaitSource, fixed={"spelling": "design"}, params=(
    Param("file", "path", path=True),
    Param("forces_file", "forces", path=True),
    Param("moments_file", "moments", path=True),
    Param("side"),
    Param("cycle", type=Annotated[int, Field(ge=0, le=1000)] | Literal["all"]),
    Param("samples", ge=32, le=100_000),
    Param("cutoff_frequency_Hz", gt=0, le=60),
    Param("force_threshold_N", gt=0, le=500),
    Param("body_mass_kg", ge=10, le=300),
    Param("height_m", ge=0.5, le=2.5),
    Param("floor_height_m", ge=-2, le=2),
    Param("pelvis_tilt_rad", ge=-1, le=1),
))

#: ``[stroke]``: how the ball screw moves over the cycle (:class:`StrokeSpec`).
STROKE = Table("stroke", StrokeSpec, (
    Param("profile"),
    Param("file", path=True),
    Param("column"),
    Param("ankle_offset_rad", ge=-1, le=1),
    # the profiles' parameters (ankleopt.stroke.TRAJECTORY_PARAMETERS; timings in _pct too)
    Param("heel_strike_level", ge=0, le=1),
    Param("dwell_end_fraction", ge=1e-3, le=0.999),
    Param("peak_delay_fraction", ge=-0.5, le=0.5),
    Param("minimum_delay_fraction", ge=-0.5, le=0.5),
    Param("return_fraction", ge=1e-3, le=0.999),
    Param("long_margin_m", ge=0, le=0.05),
    Param("short_margin_m", ge=0, le=0.05),
    Param("saturation_width_rad", ge=1e-4, le=0.5),
    *(Param(f"ankle_{kind}{k}_rad", ge=-0.5, le=0.5)
      for k in (1, 2, 3) for kind in ("cos", "sin")),
))

#: ``[load]``: the load mode and where the ground wrench acts (fields of :class:`Design`).
LOAD = Table("load", Design, at="", params=(
    Param("mode", "load_mode"),
    Param(("ankle_reference_x_m", "ankle_reference_y_m"), "ankle_reference_point",
          ge=-0.3, le=0.3),
    Param("rod_pivot"),
    Param("gravity_m_s2", ge=0, le=30),
))

#: ``[[springs]]``: one table per spring (:class:`Spring`).
SPRINGS = Table("springs", Spring, kind="list", params=(
    Param("pair", type=str, written_from="label"),
    Param("stiffness_N_per_m", ge=0, le=1e8),
    Param("free_length_m", gt=0, le=1),
    Param("preload_N", ge=-1e5, le=1e5),
    Param(("attachment_a_x_m", "attachment_a_y_m"), "attachment_a", ge=-0.5, le=0.5),
    Param(("attachment_b_x_m", "attachment_b_y_m"), "attachment_b", ge=-0.5, le=0.5),
    Param("mode"),
    Param("exponent", ge=0.5, le=3),
    Param("reference_deflection_m", gt=0, le=0.5),
    Param("engage", ge=0, le=1),
    Param("release", ge=0, le=1),
))

#: ``[screw]``: the ball screw (:class:`BallScrew`; defaults are assumptions).
SCREW = Table("screw", BallScrew, at="drive.screw", params=(
    Param("lead_m", gt=0, le=0.1),
    Param("efficiency_driving", gt=0, le=1),
    Param("efficiency_backdriven", gt=0, le=1),
    Param("inertia_kg_m2", ge=0, le=1),
    Param("diameter_m", gt=0, le=0.1),
    Param("name"),
    Param("source"),
))

#: ``[reduction]``: motor turns per screw turn, a belt stage (:class:`Reduction`).
REDUCTION = Table("reduction", Reduction, at="drive.reduction", params=(
    Param("ratio", ge=1, le=1000),
    Param("efficiency", gt=0, le=1),
    Param("input_pulley_inertia_kg_m2", ge=0, le=1),
))

#: ``[motor]``: default the maxon EC-4pole 30, 200 W, 36 V winding (:class:`Motor`).
MOTOR = Table("motor", Motor, at="drive.motor", params=(
    Param("name"),
    Param("torque_constant_N_m_per_A", gt=0, le=10),
    Param("resistance_ohm", gt=0, le=1000),
    Param("rotor_inertia_kg_m2", ge=0, le=1),
    Param("voltage_limit_V", gt=0, le=1000),
    Param("current_limit_A", gt=0, le=1000),
    Param("continuous_current_limit_A", gt=0, le=1000),
    Param("mass_kg", ge=0, le=100),
    Param("source"),
    Param("resistance_temperature_degC", "resistance_temperature", ge=-50, le=200),
    Param("max_winding_temperature_degC", "max_winding_temperature", gt=-50, le=400),
    Param("thermal_resistance_winding_housing_K_per_W", "thermal_resistance_winding_housing",
          gt=0, le=1000),
    Param("thermal_resistance_housing_ambient_K_per_W", "thermal_resistance_housing_ambient",
          gt=0, le=1000),
    Param("winding_thermal_capacitance_J_per_K", "winding_thermal_capacitance", gt=0, le=1e6),
    Param("housing_thermal_capacitance_J_per_K", "housing_thermal_capacitance", gt=0, le=1e6),
    Param("nominal_voltage_V", gt=0, le=1000),
    Param("no_load_speed_rad_s", "no_load_speed", gt=0, le=1e5),
    Param("max_speed_rad_s", "max_speed", gt=0),
))

#: ``[drive]``: the drive's own parameters (:class:`Drive`).
DRIVE = Table("drive", Drive, params=(
    Param("regeneration_efficiency", ge=0, le=1),
    Param("current_limit_A", gt=0, le=1000),
    Param("ambient_temperature_degC", "ambient_temperature", ge=-50, le=100),
    Param("battery_capacity_J", gt=0, le=1e9),
))

#: Every section, in file order.
SECTIONS = (GEOMETRY, SUBJECT, SEGMENTS, INERTIA, GAIT, STROKE, LOAD, SPRINGS, SCREW, REDUCTION,
            MOTOR, DRIVE)

#: The whole file's schema; every section is optional.
DesignFile = file_model("DesignFile", SECTIONS, Design(), schema_version=(int, ...))
GeometrySection = section_model(GEOMETRY, LinkageGeometry())


# --- reading and writing --------------------------------------------------------------------

def _check_schema_version(data: dict[str, Any], where: str) -> None:
    version = data.get("schema_version")
    if version is not None and type(version) is not int:
        raise DesignError(f"{where}: schema_version = {version!r} must be the integer "
                          f"{SCHEMA_VERSION}")
    if version is None:
        raise DesignError(f"{where}: missing 'schema_version' (this ankleopt reads "
                          f"schema_version = {SCHEMA_VERSION})")
    if version != SCHEMA_VERSION:
        raise DesignError(f"{where}: schema_version = {version!r} is not supported; this "
                          f"ankleopt reads schema_version = {SCHEMA_VERSION}")


def geometry_to_file_dict(geometry: LinkageGeometry) -> dict[str, Any]:
    """The ``[geometry]`` section for a geometry, SI keys."""
    return table_values(GEOMETRY, geometry)


def load_geometry(path: str | Path) -> LinkageGeometry:
    """Read the ``[geometry]`` section of a design or geometry TOML file.

    Raises
    ------
    DesignError
        Naming the file, the key, the value and what is allowed.
    """
    data = read_toml(path)
    _check_schema_version(data, str(path))
    where = f"{path}: [geometry]"
    section = validate_section(GeometrySection, data.get("geometry", {}), where)
    base = Path(path).parent
    return build(LinkageGeometry, where, **table_arguments(GEOMETRY, section, where, base))


def design_from_dict(data: dict[str, Any], *, where: str = "design",
                     base: Path | None = None) -> Design:
    """Build a :class:`~ankleopt.simulation.Design` from a parsed design file.

    Parameters
    ----------
    data
        The parsed TOML.
    where
        Names the file in error messages.
    base
        The folder relative file names are taken from (default: the working directory).

    Raises
    ------
    DesignError
        Naming the file (``where``), the key, the value and what is allowed.
    """
    _check_schema_version(data, where)
    file = validate_section(DesignFile, data, where)
    return read_tables(Design, SECTIONS, file, where, base or Path.cwd())


def load_design(path: str | Path) -> Design:
    """Read and validate a design file (TOML, ``schema_version = 1``).

    Relative file paths inside it are taken relative to the design file's folder.
    """
    path = Path(path)
    return design_from_dict(read_toml(path), where=str(path), base=path.parent)


def design_to_dict(design: Design, *,
                   inertia: ChainInertia | None = None) -> dict[str, Any]:
    """The design as a design-file dictionary (SI keys), readable by :func:`design_from_dict`.

    Defaults the design leaves to be resolved are written resolved: the ankle reference point
    and the springs' attachment points. With ``inertia`` (the resolved
    :class:`~ankleopt.inertia.ChainInertia`), every body is written out, defaults included.
    """
    springs = tuple(replace(s, attachment_a=a, attachment_b=b)
                    for s in design.springs for a, b in [s.attachments(design.geometry)])
    resolved = replace(design, ankle_reference_point=design.reference_point(), springs=springs,
                       inertia_overrides=(design.inertia_overrides if inertia is None
                                          else inertia.as_dict()))
    return {"schema_version": SCHEMA_VERSION, **write_tables(SECTIONS, resolved)}


def write_design(design: Design, path: str | Path) -> Path:
    """Write a design file (TOML) atomically; :func:`load_design` reads it back exactly."""
    import tomli_w

    from ankleopt.io.atomic import write_text

    header = "# ankleopt design file, SI units (every key: ankleopt's docs/example_design.toml)\n"
    return write_text(path, header + tomli_w.dumps(design_to_dict(design)))
