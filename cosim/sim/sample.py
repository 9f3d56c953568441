"""The record of one UAV step that the loop produces and the recorder writes (``/uav/<id>/state``,
``/uav/<id>/fix``, ``/tf``)."""

from __future__ import annotations

from typing import NamedTuple


class UavSample(NamedTuple):
    """One recorded step of one UAV (local frame: x east, y north; angles in radians).

    An immutable named tuple, like :class:`cosim.flight.vehicle.AircraftState`: one is built
    per UAV per recorded step, and a frozen dataclass of 15 fields costs about 2.8 us to
    build against about 0.5 us (a fifth of the recorder's cost per pose).

    Attributes
    ----------
    x_m, y_m : float
        Position, metres.
    altitude_m : float
        Height above the origin's ground, metres.
    roll_rad, pitch_rad : float
        Attitude: roll positive right wing down, pitch positive nose up.
    heading_rad : float
        Heading, clockwise from north.
    airspeed_mps : float
    course_deg, course_cmd_deg : float
        Course over ground and its command, degrees clockwise from north.
    xtrack_m : float
        Cross-track distance to the planned path, metres.
    throttle : float
        Throttle command, 0..1.
    bank_deg : float
        Bank angle, degrees.
    planned_m : (float, float) or None
        Where a plan with time steps puts the UAV at this time, metres; ``None`` otherwise.
    lat_deg, lon_deg : float or None
        Geodetic position, degrees, when the source has it (the flight model does); ``None``
        makes the recorder convert ``x_m``, ``y_m`` through the scenario's local frame.
    """

    x_m: float
    y_m: float
    altitude_m: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    airspeed_mps: float
    course_deg: float
    course_cmd_deg: float
    xtrack_m: float
    throttle: float
    bank_deg: float
    planned_m: tuple[float, float] | None = None
    lat_deg: float | None = None
    lon_deg: float | None = None
