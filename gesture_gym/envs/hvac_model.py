"""A classroom's heat balance: a 3R2C lumped-capacitance model, its weather, schedule and heat pump.

Form: indoor air (with furniture) and the building's thermal mass as two capacities, the 2R2C
"TiTe" model of Bacher & Madsen (Energy and Buildings 43, 2011) with a third resistance straight
from the air to outdoors (windows and ventilation), as reduced-order models for MPC write it:

    C_in dT_in/dt = (T_m - T_in)/R_im + H_ia (T_out - T_in) + Q_hp + Q_int + f_air Q_sol
    C_m  dT_m/dt  = (T_in - T_m)/R_im + (T_out - T_m)/R_mo + (1 - f_air) Q_sol

Values, for one top-floor classroom of 8 m x 8 m x 3 m (64 m2) with an 8 m2 south window:
- C_m: ISO 13790's "medium" class, 165 kJ/(m2 K) of floor: 10.6 MJ/K; R_im from its
  h_ms = 9.1 W/(m2 K) over A_m = 2.5 A_f: 1/1456 K/W.
- C_in: the air (192 m3, 0.23 MJ/K) times about 9 for furniture and light surfaces: 2.0 MJ/K.
- R_mo: 16 m2 of wall at U 0.35 and 64 m2 of roof at U 0.25 W/(m2 K): 21.6 W/K.
- H_ia: the window (U 1.4: 11.2 W/K) plus ventilation: 8 l/s a pupil for 24 pupils through a 75 %
  heat-recovery unit while occupied (58 W/K), infiltration of 0.3 air changes an hour otherwise (19 W/K).
- Q_int: 24 pupils at 70 W sensible, lights and a projector 600 W, while occupied: 2.28 kW.
- Q_sol: 8 m2 of glass, g 0.5, up to 600 W/m2 on the south facade at noon times the day's
  clearness: at most 2.4 kW; half reaches the air, half the mass.
- Heat pump: an air-to-air unit of 1.5 kW electric; heating COP is 0.45 of Carnot between the air
  plus 15 K and outdoors minus 5 K; cooling EER 0.45 of Carnot between the air minus 10 K and
  outdoors plus 10 K; both clipped to [1, 5].
Temperatures in degrees Celsius, powers in W, time in seconds inside, hours outside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

C_IN, C_M = 2.0e6, 10.56e6  # J/K
R_IM, R_MO = 1.0 / 1456.0, 1.0 / 21.6  # K/W
H_WINDOW, H_VENT_OCCUPIED, H_VENT_EMPTY = 11.2, 58.0, 19.0  # W/K
Q_OCCUPANTS = 24 * 70.0 + 600.0  # W
WINDOW_AREA, G_VALUE, SOLAR_PEAK, SOLAR_TO_AIR = 8.0, 0.5, 600.0, 0.5
P_MAX = 1500.0  # W electric
CARNOT_SHARE, COP_LOW, COP_HIGH = 0.45, 1.0, 5.0
OCCUPIED_HOURS = (8.0, 16.0)  # a school day
COMFORT_OCCUPIED, COMFORT_EMPTY = (20.0, 24.0), (16.0, 28.0)  # degC
PRICE_OFF, PRICE_STANDARD, PRICE_PEAK = 0.12, 0.24, 0.36  # per kWh
PEAK_HOURS = ((7.0, 10.0), (17.0, 21.0))
OFF_PEAK_HOURS = ((0.0, 7.0), (22.0, 24.0))


@dataclass(frozen=True)
class Day:
    """A seeded day's weather: outdoor temperature and clearness per hour (25 points, 0-24 h)."""

    t_out: np.ndarray
    clearness: float

    def outdoor(self, hour: float) -> float:
        """Outdoor temperature (degC) at `hour`, linear between the hourly points."""
        return float(np.interp(hour % 24.0, np.arange(25.0), self.t_out))

    def solar(self, hour: float) -> float:
        """Solar gain through the window (W): a half-sine from 07:00 to 17:00 scaled by clearness."""
        h = hour % 24.0
        if not 7.0 < h < 17.0:
            return 0.0
        return WINDOW_AREA * G_VALUE * SOLAR_PEAK * self.clearness * math.sin(math.pi * (h - 7.0) / 10.0)


def seeded_day(rng: np.random.Generator) -> Day:
    """A spring or autumn school day: mean 0-18 degC, a 3-6 K swing peaking at 15:00, AR(1) noise."""
    mean, swing = rng.uniform(0.0, 18.0), rng.uniform(3.0, 6.0)
    hours = np.arange(25.0)
    noise = np.zeros(25)
    for k in range(1, 25):
        noise[k] = 0.8 * noise[k - 1] + rng.normal(0.0, 0.5)
    t_out = mean + swing * np.cos(2.0 * math.pi * (hours - 15.0) / 24.0) + noise
    return Day(t_out=t_out, clearness=float(rng.uniform(0.15, 1.0)))


def occupied(hour: float) -> bool:
    """Whether the class is in (08:00-16:00)."""
    return OCCUPIED_HOURS[0] <= hour % 24.0 < OCCUPIED_HOURS[1]


def comfort_band(hour: float) -> tuple[float, float]:
    """The comfort band (degC): 20-24 while occupied, 16-28 while empty."""
    return COMFORT_OCCUPIED if occupied(hour) else COMFORT_EMPTY


def price(hour: float) -> float:
    """Electricity price per kWh at `hour`: off-peak at night, peak 07-10 and 17-21."""
    h = hour % 24.0
    if any(a <= h < b for a, b in PEAK_HOURS):
        return PRICE_PEAK
    if any(a <= h < b for a, b in OFF_PEAK_HOURS):
        return PRICE_OFF
    return PRICE_STANDARD


def heating_cop(t_in: float, t_out: float) -> float:
    """Heating COP: CARNOT_SHARE of Carnot between t_in + 15 K and t_out - 5 K, clipped to [1, 5]."""
    hot, cold = t_in + 15.0 + 273.15, t_out - 5.0 + 273.15
    carnot = hot / max(hot - cold, 1e-6)
    return float(np.clip(CARNOT_SHARE * carnot, COP_LOW, COP_HIGH))


def cooling_eer(t_in: float, t_out: float) -> float:
    """Cooling EER: CARNOT_SHARE of Carnot between t_in - 10 K and t_out + 10 K, clipped to [1, 5]."""
    cold, hot = t_in - 10.0 + 273.15, t_out + 10.0 + 273.15
    carnot = cold / max(hot - cold, 1e-6)
    return float(np.clip(CARNOT_SHARE * carnot, COP_LOW, COP_HIGH))


def heat_pump(action: float, t_in: float, t_out: float) -> tuple[float, float]:
    """(electric W, thermal W into the air) for action in [-1, 1]: + heats, - cools, |a| of P_MAX."""
    a = min(max(float(action), -1.0), 1.0)
    electric = abs(a) * P_MAX
    if a >= 0.0:
        return electric, electric * heating_cop(t_in, t_out)
    return electric, -electric * cooling_eer(t_in, t_out)


@dataclass(frozen=True)
class Flows:
    """Heat flows (W) at one instant; positive into the node they name."""

    envelope_air: float  # outdoors -> air, through the window and ventilation
    envelope_mass: float  # outdoors -> mass, through walls and roof
    air_to_mass: float
    hp: float
    internal: float
    solar_air: float
    solar_mass: float

    def derivatives(self) -> tuple[float, float]:
        """(dT_in/dt, dT_m/dt) in K/s."""
        d_in = self.envelope_air - self.air_to_mass + self.hp + self.internal + self.solar_air
        d_m = self.envelope_mass + self.air_to_mass + self.solar_mass
        return d_in / C_IN, d_m / C_M


EXTERNAL_FLOWS = ("envelope_air", "envelope_mass", "hp", "internal", "solar_air", "solar_mass")


def flows(t_in: float, t_m: float, t_out: float, q_hp: float, q_sol: float, occ: bool) -> Flows:
    """The heat flows at state (t_in, t_m) with outdoor t_out, heat pump q_hp and sun q_sol (W)."""
    h_ia = H_WINDOW + (H_VENT_OCCUPIED if occ else H_VENT_EMPTY)
    return Flows(
        envelope_air=h_ia * (t_out - t_in),
        envelope_mass=(t_out - t_m) / R_MO,
        air_to_mass=(t_in - t_m) / R_IM,
        hp=q_hp,
        internal=Q_OCCUPANTS if occ else 0.0,
        solar_air=SOLAR_TO_AIR * q_sol,
        solar_mass=(1.0 - SOLAR_TO_AIR) * q_sol,
    )


def steady_state(t_out: float, q_air: float, q_mass: float, occ: bool) -> tuple[float, float]:
    """(T_in, T_m) that hold still with constant outdoor t_out and gains q_air, q_mass (W)."""
    h_ia = H_WINDOW + (H_VENT_OCCUPIED if occ else H_VENT_EMPTY)
    g_im, g_mo = 1.0 / R_IM, 1.0 / R_MO
    a = np.array([[h_ia + g_im, -g_im], [-g_im, g_im + g_mo]])
    b = np.array([h_ia * t_out + q_air, g_mo * t_out + q_mass])
    t_in, t_m = np.linalg.solve(a, b)
    return float(t_in), float(t_m)
