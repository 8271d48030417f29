"""`firedevs rothermel` (head fire and its decomposition onto a cell's 8, 16 or 24 neighbours) and `firedevs fuels`;
`add_neighbourhood_option`, the `--neighbourhood` option of every command that takes one."""

from __future__ import annotations

import argparse
import json

import numpy as np

from firedevs import units
from firedevs.fire import (
    FUEL_MODELS,
    FireInputError,
    FuelMoisture,
    HerbaceousTransfer,
    Neighbourhood,
    SpreadOptions,
    WindHeight,
    WindLimit,
    move_name,
    neighbour_angles_deg,
    neighbour_bearings_deg,
    neighbour_distances_m,
    neighbour_offsets,
    neighbourhood_of,
    surface_fire,
)
from firedevs.fire.ellipse import neighbour_delays

# Defaults for the moistures not given: the 10-h and 100-h classes 1 and 2 points wetter than the 1-h, as in
# every dead-moisture scenario of Scott and Burgan (2005, p. 12), and their "low" live scenario L2.
_STEP_10H = 0.01
_STEP_100H = 0.02
_DEFAULT_HERB = 0.60
_DEFAULT_WOODY = 0.90
_CELL_SIDE_M = 1.0

# The library names its arguments; the user typed these flags.
_FLAG = {
    "fuel": "--fuel",
    "dead_1h": "--m1h",
    "dead_10h": "--m10h",
    "dead_100h": "--m100h",
    "live_herb": "--mherb",
    "live_woody": "--mwoody",
    "wind_speed_mps": "--wind",
    "wind_from_deg": "--wind-from",
    "slope_deg": "--slope",
    "aspect_deg": "--aspect",
    "length_to_breadth": "--lw",
    "wind_adjustment_factor": "--waf",
}
# The moistures whose default is --m1h plus a step: their `args` attribute and the step.
_DEFAULT_FROM_M1H = {"dead_10h": ("m10h", _STEP_10H), "dead_100h": ("m100h", _STEP_100H)}
# `--wind-limit on` is Rothermel's (1972, eq. 87) cap, the one behave and FARSITE apply.
_WIND_LIMITS = {"on": WindLimit.ROTHERMEL_1972, "off": WindLimit.NONE}


class CommandInputError(FireInputError):
    """A fire input error restated with the command-line flag at fault."""


def _neighbourhood(text: str) -> Neighbourhood:
    """argparse's type of ``--neighbourhood``: the count typed, checked by `firedevs.fire.neighbourhood_of`."""
    try:
        count: int | str = int(text)
    except ValueError:
        count = text  # not an integer ("moore", "8.0"): refused below like any other value
    try:
        return neighbourhood_of(count)
    except FireInputError as error:
        raise argparse.ArgumentTypeError(str(error).removeprefix(f"{error.argument}: ")) from None


def add_neighbourhood_option(parser: argparse.ArgumentParser, default: Neighbourhood | None, what: str) -> None:
    """``--neighbourhood {8,16,24}``: ``args.neighbourhood`` is a `Neighbourhood`, or ``default`` when not given
    (None: keep the scenario's own). A bad value exits with status 2 and says what is expected."""
    parser.add_argument("--neighbourhood", type=_neighbourhood, default=default, metavar="{8,16,24}",
                        help=f"the cells a burning cell spreads to: 8 (Moore, the spec's), 16 (and the knight's "
                        f"moves), 24 (the 5 x 5 square) ({what})")  # fmt: skip


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `rothermel` and `fuels` sub-commands."""
    rothermel = subparsers.add_parser(
        "rothermel",
        help="surface fire spread of one cell and its decomposition onto its 8, 16 or 24 neighbours",
        description="Rothermel (1972) head-fire spread with behave's wind-slope combination, then the spec's "
        "elliptical decomposition onto the neighbours of a 1 m cell (8 by default; --neighbourhood 16 or 24).  "
        "Directions are degrees clockwise from north; the wind is the direction it blows FROM; the aspect is "
        "the direction the slope faces.",
    )
    rothermel.add_argument("--fuel", type=int, required=True, help="fuel model code: 1-13, 91-99 or 101-204")
    rothermel.add_argument("--m1h", type=float, required=True, help="1-h dead fuel moisture, fraction (0.03 = 3 %%)")
    rothermel.add_argument("--m10h", type=float, help="10-h dead moisture, fraction (default: m1h + 0.01)")
    rothermel.add_argument("--m100h", type=float, help="100-h dead moisture, fraction (default: m1h + 0.02)")
    rothermel.add_argument("--mherb", type=float, default=_DEFAULT_HERB, help="live herbaceous moisture (default: %(default)s)")
    rothermel.add_argument("--mwoody", type=float, default=_DEFAULT_WOODY, help="live woody moisture (default: %(default)s)")
    rothermel.add_argument("--wind", type=float, required=True, help="wind speed at --wind-height, m/s")
    rothermel.add_argument(
        "--wind-height",
        choices=[h.value for h in WindHeight],
        default=WindHeight.MIDFLAME.value,
        help="where --wind was measured: midflame, 20 ft or 10 m (a 10-m wind is divided by 1.15 to give the "
        "20-ft one, then the 20-ft wind times the wind adjustment factor is midflame) (default: %(default)s)",
    )
    rothermel.add_argument(
        "--waf",
        type=float,
        help="wind adjustment factor, midflame / 20-ft wind, in (0, 1], for --wind-height 20ft or 10m (default: "
        "Albini and Baughman's 1979 unsheltered factor of the fuel bed depth)",
    )
    rothermel.add_argument("--wind-from", type=float, default=0.0, help="direction the wind blows from, degrees (default: 0)")
    rothermel.add_argument("--slope", type=float, default=0.0, help="slope, degrees in [0, 90) (default: 0)")
    rothermel.add_argument("--aspect", type=float, default=0.0, help="direction the slope faces, degrees (default: 0)")
    rothermel.add_argument("--lw", type=float, help="length-to-breadth ratio overriding the spec's eq. 3")
    rothermel.add_argument(
        "--wind-limit",
        choices=list(_WIND_LIMITS),
        default="on",
        help="cap the effective wind at 0.9 I_R ft/min (Rothermel 1972, eq. 87), as behave does (default: %(default)s)",
    )
    rothermel.add_argument(
        "--herb-transfer",
        choices=[t.value for t in HerbaceousTransfer],
        default=HerbaceousTransfer.SCOTT_BURGAN_2005.value,
        help="cured fraction of a dynamic model's live herbs: Scott and Burgan's (2005) line, or BehavePlus's "
        "rounded 1.333 - 1.11 M (default: %(default)s)",
    )
    add_neighbourhood_option(rothermel, Neighbourhood.MOORE_8, "default: 8")
    rothermel.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    rothermel.set_defaults(func=_run_rothermel)

    fuels = subparsers.add_parser("fuels", help="list the standard fuel models")
    fuels.add_argument("--json", action="store_true", help="print a JSON list instead of a table")
    fuels.set_defaults(func=_run_fuels)


def _run_rothermel(args: argparse.Namespace) -> int:
    try:
        report = _rothermel_report(args)
    except FireInputError as error:
        raise CommandInputError(*_blamed(error, args)) from error
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"maximum spread rate   {report['ros_max_mps']:.4f} m/s")
    print(f"direction of maximum  {report['direction_deg']:.1f} deg from north")
    print(f"midflame wind speed   {report['midflame_wind_mps']:.3f} m/s")
    limited = " (at the wind limit)" if report["wind_limited"] else ""
    print(f"effective wind speed  {report['effective_wind_mps']:.3f} m/s{limited}")
    print(f"length-to-breadth     {report['length_to_breadth']:.3f}")
    print()
    print(f"{'to':<9}{'bearing':>8}{'theta (deg)':>12}{'distance (m)':>13}{'rate (m/s)':>12}{'% of max':>10}"
          f"{'delay 1 m cell (s)':>20}")  # fmt: skip
    for row in report["directions"]:
        fraction = row["ros_mps"] / report["ros_max_mps"] if report["ros_max_mps"] > 0.0 else 0.0
        percent = float(units.fraction_to_percent(fraction))
        # Near extinction a delay has 17 or more digits before the point: in exponent form it keeps to its column.
        delay_s = row["delay_s"]
        delay = "inf" if delay_s is None else f"{delay_s:.2f}" if delay_s < 1e12 else f"{delay_s:.6e}"
        print(f"{row['compass']:<9}{row['bearing_deg']:>8.2f}{row['theta_deg']:>12.1f}{row['distance_m']:>13.4f}"
              f"{row['ros_mps']:>12.4f}{percent:>10.2f}{delay:>20}")  # fmt: skip
    return 0


def _blamed(error: FireInputError, args: argparse.Namespace) -> tuple[str, str]:
    """The flag the user typed that the error is about, and the message: an error in a 10-h or 100-h moisture
    left to its default is about --m1h, whose value the default is derived from."""
    message = str(error).split(": ", 1)[-1]
    derived = _DEFAULT_FROM_M1H.get(error.argument)
    if derived is not None and getattr(args, derived[0]) is None:
        option, step = derived
        return "--m1h", f"the default --{option} is --m1h + {step:g}, which {message}; give --{option}"
    return _FLAG.get(error.argument, error.argument), message


def _rothermel_report(args: argparse.Namespace) -> dict:
    moisture = FuelMoisture(
        args.m1h,
        args.m1h + _STEP_10H if args.m10h is None else args.m10h,
        args.m1h + _STEP_100H if args.m100h is None else args.m100h,
        args.mherb,
        args.mwoody,
    )
    options = SpreadOptions(
        wind_height=WindHeight(args.wind_height),
        wind_adjustment_factor=args.waf,
        wind_limit=_WIND_LIMITS[args.wind_limit],
        length_to_breadth=args.lw,
        herbaceous_transfer=HerbaceousTransfer(args.herb_transfer),
    )
    fire = surface_fire(args.fuel, moisture, args.wind, args.wind_from, args.slope, args.aspect, options)
    neighbourhood = args.neighbourhood
    rates = fire.neighbour_rates(neighbourhood)
    delays = neighbour_delays(rates, _CELL_SIDE_M, neighbourhood)
    thetas = neighbour_angles_deg(fire.direction_deg, neighbourhood)
    bearings = neighbour_bearings_deg(neighbourhood)
    distances = neighbour_distances_m(_CELL_SIDE_M, neighbourhood)
    return {
        "ros_max_mps": fire.ros_max_mps,
        "direction_deg": fire.direction_deg,
        "effective_wind_mps": fire.effective_wind_mps,
        "midflame_wind_mps": fire.midflame_wind_mps,
        "wind_limited": fire.wind_limited,
        "length_to_breadth": fire.length_to_breadth,
        "neighbourhood": int(neighbourhood),
        "directions": [
            {
                "compass": move_name(d_row, d_col),
                "offset": [d_row, d_col],
                "bearing_deg": float(bearing),
                "distance_m": float(distance),
                "theta_deg": float(theta),
                "ros_mps": float(rate),
                # JSON has no infinity: a cell that never ignites has a null delay.
                "delay_s": float(delay) if np.isfinite(delay) else None,
            }
            for (d_row, d_col), bearing, distance, theta, rate, delay in zip(
                neighbour_offsets(neighbourhood), bearings, distances, thetas, rates, delays, strict=True
            )
        ],
    }


def _run_fuels(args: argparse.Namespace) -> int:
    models = list(FUEL_MODELS.values())
    if args.json:
        print(json.dumps([{"code": m.code, "name": m.short_name, "description": m.name, "source": m.fuel_set.value,
                           "dynamic": m.dynamic} for m in models]))  # fmt: skip
        return 0
    print(f"{'code':>4}  {'name':<5} {'type':<8} description")
    for m in models:
        kind = "nonburn" if not m.burnable else ("dynamic" if m.dynamic else "static")
        print(f"{m.code:>4}  {m.short_name:<5} {kind:<8} {m.name}")
    return 0
