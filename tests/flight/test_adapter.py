"""The JSBSim adapter: loading, SI units, wind, freezing, and errors on broken models."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cosim.errors import FlightError
from cosim.flight.jsbsim_adapter import M_PER_FT, JSBSimAdapter
from cosim.scenario.wind import Wind


def _loaded(aircraft_dir: Path) -> JSBSimAdapter:
    a = JSBSimAdapter(aircraft_dir, 1 / 120)
    a.initialise(lat_deg=39.65, lon_deg=-79.95, h_sl_m=350.0, heading_rad=1.0,
                 airspeed_mps=13.41, alpha_rad=0.03, terrain_m=300.0)
    return a


def test_si_units_round_trip(aircraft_dir):
    a = _loaded(aircraft_dir)
    assert a.get("airspeed_mps") == pytest.approx(13.41, abs=1e-6)
    assert a.get("h_sl_m") == pytest.approx(350.0, abs=1e-6)
    assert a.get("heading_rad") == pytest.approx(1.0, abs=1e-9)
    assert a.get("alpha_rad") == pytest.approx(0.03, abs=1e-6)
    # The raw property is in feet per second: the node's scale converts.
    assert a.fdm["velocities/vt-fps"] * M_PER_FT == pytest.approx(13.41, abs=1e-6)
    # Standard atmosphere near 350 m: 1.18-1.19 kg/m^3; JSBSim's WGS84 gravitation (without
    # the centrifugal part) is about 9.82 m/s^2.
    assert 1.17 < a.get("rho_kgm3") < 1.20
    assert 9.78 < a.get("gravity_mps2") < 9.84


def test_mass_and_geometry_in_si(mav85_dir, zagi_dir):
    m = _loaded(mav85_dir)
    assert m.get("mass_kg") == pytest.approx(0.085, rel=1e-6)
    assert m.get("wing_area_m2") == pytest.approx(0.045, rel=1e-6)
    assert m.get("span_m") == pytest.approx(0.45, rel=1e-6)
    z = _loaded(zagi_dir)
    assert z.get("mass_kg") == pytest.approx(1.56, rel=1e-6)
    assert z.get("span_m") == pytest.approx(1.4224, rel=1e-6)


def test_wind_set_in_si_and_airspeed_kept(mav85_dir):
    a = JSBSimAdapter(mav85_dir, 1 / 120)
    a.set_wind(east_mps=3.0, north_mps=-2.0, down_mps=0.5)
    a.initialise(lat_deg=0.0, lon_deg=0.0, h_sl_m=500.0, heading_rad=0.0, airspeed_mps=13.41,
                 alpha_rad=0.03)
    a.freeze(True)
    a.run()
    assert a.get("wind_east_mps") == pytest.approx(3.0, abs=1e-9)
    assert a.get("wind_north_mps") == pytest.approx(-2.0, abs=1e-9)
    assert a.get("wind_down_mps") == pytest.approx(0.5, abs=1e-9)
    # Airspeed as asked whatever the wind; ground velocity = air velocity + wind.
    assert a.get("airspeed_mps") == pytest.approx(13.41, abs=1e-3)
    assert a.get("v_east_mps") == pytest.approx(3.0, abs=0.05)
    assert a.get("v_north_mps") == pytest.approx(13.41 * math.cos(0.03) - 2.0, abs=0.05)


def test_freeze_holds_the_airframe_but_spins_the_propeller(mav85_dir):
    a = _loaded(mav85_dir)
    a.set("throttle_cmd", 0.5)
    a.freeze(True)
    lat = a.get("lat_rad")
    for _ in range(60):
        a.run()
    assert a.get("lat_rad") == lat
    assert a.get("prop_rpm") > 5000.0
    a.freeze(False)
    for _ in range(10):
        a.run()
    assert a.get("lat_rad") != lat


def test_missing_model_is_a_flight_error(tmp_path):
    with pytest.raises(FlightError, match="no nothing.xml"):
        JSBSimAdapter(tmp_path / "aircraft" / "nothing", 1 / 120)


def test_broken_model_is_a_flight_error(tmp_path):
    folder = tmp_path / "aircraft" / "broken"
    folder.mkdir(parents=True)
    (folder / "broken.xml").write_text('<fdm_config name="broken"/>')
    with pytest.raises(FlightError, match="cannot load"):
        JSBSimAdapter(folder, 1 / 120)


def test_unknown_property_is_a_flight_error(mav85_dir):
    a = JSBSimAdapter(mav85_dir, 1 / 120)
    with pytest.raises(FlightError, match="no property"):
        a.raw_node("nowhere/nothing-at-all")


def test_wind_validation():
    assert Wind(turbulence="moderate").turbulence_w20_mps == pytest.approx(15.43)
    assert Wind(turbulence=4.0).turbulence_w20_mps == 4.0
    assert Wind().turbulence_w20_mps == 0.0
    with pytest.raises(ValueError):
        Wind(turbulence="hurricane")
    with pytest.raises(ValueError):
        Wind(turbulence=-1.0)
