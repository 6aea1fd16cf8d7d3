#!/usr/bin/env python3
"""Generate tests/data/aberration_beta_pic.csv: astropy's apparent direction of β Pictoris seen
from a spacecraft on a 505 km sun-synchronous orbit, the reference of tests/aberration.rs.

A development tool, not run by the tests (they read the committed CSV). Run it in a scratch
virtual environment, outside the project's (scripts/python-env), with the pinned astropy:

    python3 -m venv /tmp/astropy-venv
    /tmp/astropy-venv/bin/python -m pip install astropy==8.0.3
    /tmp/astropy-venv/bin/python scripts/gen_aberration_beta_pic.py > tests/data/aberration_beta_pic.csv

Star: β Pictoris (HIP 27321), ICRS J2000.0 place of SIMBAD (RA 05h47m17.09s, Dec −51°03′59.4″)
and the Hipparcos new-reduction proper motion (van Leeuwen 2007: μα* = 4.65, μδ = 83.10 mas/yr),
the [payload] defaults of hil-config/picsat.toml. For each of 12 epochs (UTC) of 2026-2027 and a
made-up spacecraft state on a circular 505 km orbit inclined 97.45° (RAAN and argument of
latitude varied per epoch), the columns are:

* `utc`; the star's `ra_deg,dec_deg,pm_ra_cosdec_masyr,pm_dec_masyr`; the spacecraft's GCRS
  `x_m,y_m,z_m,vx_mps,vy_mps,vz_mps`;
* `u_x,u_y,u_z`: the ICRS direction at the epoch, `SkyCoord.apply_space_motion` from J2000.0
  (erfa `pmsafe`; parallax 51.44 mas and zero radial velocity given only for the space motion);
* `vb_x_mps,vb_y_mps,vb_z_mps`: the Earth's barycentric velocity,
  `get_body_barycentric_posvel('earth')` with the 'builtin' ephemeris (erfa `epv00`);
* `ab_x,ab_y,ab_z`: erfa `ab` (aberration only, no light deflection) of `u` for the observer's
  barycentric velocity (Earth + spacecraft) and heliocentric distance;
* `geo_x,geo_y,geo_z`: `u` (without distance: no parallax) transformed to `GCRS(obstime)`, a
  geocentric observer: light deflection by the Sun and annual aberration;
* `app_x,app_y,app_z`: the same to `GCRS(obstime, obsgeoloc, obsgeovel)` of the spacecraft:
  deflection, annual and orbital aberration.

Numbers are Python `repr` floats (shortest round trip).
"""
import math
import sys

import astropy
import astropy.units as u
import erfa
import numpy as np
from astropy.constants import c as C
from astropy.coordinates import (
    GCRS,
    CartesianRepresentation,
    SkyCoord,
    get_body_barycentric,
    get_body_barycentric_posvel,
    solar_system_ephemeris,
)
from astropy.time import Time
from astropy.utils import iers

iers.conf.auto_download = False  # nothing here needs UT1 or polar motion: no network

RA_DEG = (5 + 47 / 60 + 17.09 / 3600) * 15
DEC_DEG = -(51 + 3 / 60 + 59.4 / 3600)
PM_RA_COSDEC_MASYR = 4.65
PM_DEC_MASYR = 83.10
PARALLAX_MAS = 51.44  # Hipparcos new reduction; for apply_space_motion only

MU = 3.986004415e14
A_M = 6378137.0 + 505e3
INC = math.radians(97.45)

EPOCHS = [
    "2026-01-07T03:14:00",
    "2026-02-25T11:02:41",
    "2026-03-20T14:46:00",
    "2026-04-29T18:45:30",
    "2026-06-21T08:24:00",
    "2026-08-10T21:05:00",
    "2026-09-23T00:05:00",
    "2026-11-15T09:20:00",
    "2027-01-03T02:33:00",
    "2027-05-05T04:40:00",
    "2027-07-05T23:59:00",
    "2027-10-18T13:13:13",
]


def state(k):
    """A circular 505 km, 97.45° orbit state (GCRS, m and m/s), RAAN and latitude varied."""
    raan = math.radians(100.0 + 30.0 * k)
    lat = math.radians(37.0 + 83.0 * k)
    so, co = math.sin(raan), math.cos(raan)
    su, cu = math.sin(lat), math.cos(lat)
    si, ci = math.sin(INC), math.cos(INC)
    r = A_M * np.array([co * cu - so * su * ci, so * cu + co * su * ci, su * si])
    v = math.sqrt(MU / A_M) * np.array(
        [-co * su - so * cu * ci, -so * su + co * cu * ci, cu * si]
    )
    return r, v


def unit(sc):
    x = sc.cartesian.xyz.value
    return x / np.linalg.norm(x)


def main():
    solar_system_ephemeris.set("builtin")
    star0 = SkyCoord(
        ra=RA_DEG * u.deg,
        dec=DEC_DEG * u.deg,
        pm_ra_cosdec=PM_RA_COSDEC_MASYR * u.mas / u.yr,
        pm_dec=PM_DEC_MASYR * u.mas / u.yr,
        distance=(1000.0 / PARALLAX_MAS) * u.pc,
        radial_velocity=0.0 * u.km / u.s,
        frame="icrs",
        obstime=Time("J2000.0"),
    )
    cols = ["utc", "ra_deg", "dec_deg", "pm_ra_cosdec_masyr", "pm_dec_masyr"]
    cols += ["x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"]
    for p in ["u", "vb", "ab", "geo", "app"]:
        cols += [f"{p}_{a}" + ("_mps" if p == "vb" else "") for a in "xyz"]
    print(",".join(cols))
    c = C.to_value(u.m / u.s)
    for k, utc in enumerate(EPOCHS):
        t = Time(utc, scale="utc")
        r, v = state(k)
        moved = star0.apply_space_motion(new_obstime=t)
        # the direction only: no parallax in the transforms below
        star = SkyCoord(ra=moved.ra, dec=moved.dec, frame="icrs")
        u_icrs = unit(star)
        pb, vb = get_body_barycentric_posvel("earth", t)
        vb = vb.xyz.to_value(u.m / u.s)
        eh = (get_body_barycentric("earth", t) - get_body_barycentric("sun", t)).xyz
        eh = eh.to_value(u.m) + r
        em_au = np.linalg.norm(eh) / u.au.to(u.m)
        vo = (vb + v) / c
        ab = erfa.ab(u_icrs, vo, em_au, math.sqrt(1.0 - vo @ vo))
        geo = unit(star.transform_to(GCRS(obstime=t)))
        frame = GCRS(
            obstime=t,
            obsgeoloc=CartesianRepresentation(r * u.m),
            obsgeovel=CartesianRepresentation(v * u.m / u.s),
        )
        app = unit(star.transform_to(frame))
        row = [utc + "Z", RA_DEG, DEC_DEG, PM_RA_COSDEC_MASYR, PM_DEC_MASYR]
        row += list(r) + list(v) + list(u_icrs) + list(vb) + list(ab) + list(geo) + list(app)
        print(",".join(x if isinstance(x, str) else repr(float(x)) for x in row))
    print(
        f"astropy {astropy.__version__}, pyerfa {erfa.__version__}, numpy {np.__version__}",
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()
