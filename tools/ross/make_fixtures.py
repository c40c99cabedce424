#!/usr/bin/env python3
"""Generate ROSS reference fixtures for bbsim's `import-ross` importer.

Builds a handful of small rotors with ROSS (ross-rotordynamics on PyPI),
saves each with ``Rotor.save(<name>.toml)``, reloads it with ``Rotor.load``
and runs ``run_modal`` on the *reloaded* rotor, so the modal fixtures belong
to exactly what is in the TOML file.  Only lateral modes are written (see
ROSS_NOTES.md, "Classifying lateral modes").

Usage (ROSS needs Python >= 3.13; the venv lives outside the repo):

    /root/.pyenv/versions/3.13.0/bin/python3.13 -m venv /work/rossenv
    /work/rossenv/bin/pip install ross-rotordynamics==3.1.0
    cd /work/main && /work/rossenv/bin/python tools/ross/make_fixtures.py

Outputs go to crates/bbsim-core/tests/fixtures/ross/ (``--out`` to change):

    <name>.toml            Rotor.save() output (ROSS's own format)
    <name>.modes.json      lateral modes at several speeds
    element_matrices.json  lateral 8x8 M, K, G of single shaft elements
    cylindrical.matrices.json  lateral global M, K, G of cylindrical at 0 rad/s
"""

import os
import sys

# Determinism: ROSS assembles its global matrices by iterating over a set() of
# elements (hash of the tag string), so the summation order, and hence the last
# bits of every result, depend on PYTHONHASHSEED. Pin it (and BLAS threads) by
# re-executing ourselves once.
if os.environ.get("PYTHONHASHSEED") != "0":
    env = dict(os.environ, PYTHONHASHSEED="0", OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.execve(sys.executable, [sys.executable] + sys.argv, env)

import argparse  # noqa: E402
import contextlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg as la  # noqa: E402



@contextlib.contextmanager
def _quiet_fds():
    """Silence fds 1 and 2 (C-level prints too)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(
            io.StringIO()
        ), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved + [devnull]:
            os.close(fd)


# Importing ross pulls in `ccp`/CoolProp, which print REFPROP noise; keep it quiet.
with _quiet_fds():
    import ross as rs

COMMAND = "cd /work/main && /work/rossenv/bin/python tools/ross/make_fixtures.py"
REPO = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO / "crates" / "bbsim-core" / "tests" / "fixtures" / "ross"

BASE_SPEEDS = [0.0, 500.0, 1500.0]
N_LATERAL = 10  # lateral modes written per speed

# ROSS 6-DOF local order per node: x, y, z, alpha, beta, theta.
# Lateral subset of a 12x12 shaft element matrix, in the order
# [x0, y0, alpha0, beta0, x1, y1, alpha1, beta1]:
LATERAL_ELEMENT_IDX = [0, 1, 3, 4, 6, 7, 9, 10]


def steel():
    return rs.Material(name="Steel", rho=7810.0, E=211e9, G_s=81.2e9)


def cylindrical_shaft(n_el=6, L=0.25, od=0.05, **kw):
    mat = steel()
    return [rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat, **kw) for _ in range(n_el)]


def two_disks():
    mat = steel()
    return [
        rs.DiskElement.from_geometry(n=2, material=mat, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4, material=mat, width=0.07, i_d=0.05, o_d=0.35),
    ]


# --------------------------------------------------------------------------
# rotors
# --------------------------------------------------------------------------


def rotor_cylindrical():
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=0.8e6, cxx=0.0),
        rs.BearingElement(n=6, kxx=1e6, kyy=0.8e6, cxx=0.0),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


def rotor_conical():
    mat = steel()
    shaft = [
        # cylindrical solid
        rs.ShaftElement(L=0.20, idl=0.0, odl=0.06, material=mat),
        # conical solid
        rs.ShaftElement(L=0.20, idl=0.0, odl=0.06, idr=0.0, odr=0.09, material=mat),
        # cylindrical hollow
        rs.ShaftElement(L=0.15, idl=0.03, odl=0.09, material=mat),
        # conical hollow, different inner diameters at both ends (growing)
        rs.ShaftElement(L=0.25, idl=0.03, odl=0.09, idr=0.04, odr=0.12, material=mat),
        # conical hollow, shrinking
        rs.ShaftElement(L=0.25, idl=0.04, odl=0.12, idr=0.02, odr=0.07, material=mat),
        # conical, hollow at the left end, solid at the right end
        rs.ShaftElement(L=0.20, idl=0.02, odl=0.07, idr=0.0, odr=0.06, material=mat),
        # cylindrical solid
        rs.ShaftElement(L=0.20, idl=0.0, odl=0.06, material=mat),
    ]
    disks = [
        rs.DiskElement(n=3, m=25.0, Id=0.25, Ip=0.45),
        rs.DiskElement.from_geometry(n=5, material=mat, width=0.04, i_d=0.07, o_d=0.20),
    ]
    # NB: no PointMass here. ROSS 3.1.0 gives every PointMass 3 extra global
    # DOFs, so a PointMass on a shaft node leaves 3 empty DOFs and a singular
    # M (LinAlgError in run_modal). Point masses live on off-shaft nodes; see
    # rotor_linked_support().
    # isotropic, damped; kyy/cyy left to their defaults (= kxx/cxx)
    bearings = [
        rs.BearingElement(n=1, kxx=5e6, cxx=1e3),
        rs.BearingElement(n=7, kxx=5e6, cxx=1e3),
    ]
    return rs.Rotor(shaft, disks, bearings)


SD_FREQ = [100.0, 300.0, 600.0, 900.0, 1200.0, 1600.0]
SD_BEARING = dict(
    kxx=[1.0e6, 1.3e6, 1.7e6, 2.1e6, 2.5e6, 3.0e6],
    kyy=[0.8e6, 1.0e6, 1.4e6, 1.8e6, 2.2e6, 2.6e6],
    kxy=[2.0e4, 6.0e4, 1.2e5, 2.0e5, 2.8e5, 4.0e5],
    kyx=[-2.0e4, -6.0e4, -1.2e5, -2.0e5, -2.8e5, -4.0e5],
    # non-monotonic on purpose (exercises the PCHIP zero-slope rule)
    cxx=[3.0e2, 6.0e2, 9.0e2, 8.0e2, 6.0e2, 5.0e2],
    cyy=[2.5e2, 5.0e2, 8.0e2, 8.5e2, 7.0e2, 6.0e2],
    cxy=[2.0e1, 3.0e1, 4.0e1, 3.5e1, 3.0e1, 2.0e1],
    cyx=[-2.0e1, -3.0e1, -4.0e1, -3.5e1, -3.0e1, -2.0e1],
)
SD_SEAL_FREQ = [0.0, 400.0, 800.0, 1200.0, 1600.0]
SD_SEAL = dict(
    kxx=[2.0e5, 2.2e5, 2.6e5, 3.2e5, 4.0e5],
    kyy=[2.0e5, 2.2e5, 2.6e5, 3.2e5, 4.0e5],
    kxy=[0.0, 4.0e4, 9.0e4, 1.5e5, 2.2e5],
    kyx=[0.0, -4.0e4, -9.0e4, -1.5e5, -2.2e5],
    cxx=[1.0e2, 1.1e2, 1.3e2, 1.4e2, 1.5e2],
    cyy=[1.0e2, 1.1e2, 1.3e2, 1.4e2, 1.5e2],
)


def rotor_speed_dependent():
    bearings = [
        # table on the whirl-frequency axis (PCHIP)
        rs.BearingElement(n=0, frequency=SD_FREQ, **SD_BEARING),
        # same table on the rotor-speed axis (PCHIP)
        rs.BearingElement(n=6, speed=SD_FREQ, **SD_BEARING),
        # seal with its own (frequency) table, linear interpolation
        rs.SealElement(
            n=3, frequency=SD_SEAL_FREQ, interpolation="linear", seal_leakage=0.1, **SD_SEAL
        ),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


GRID_SPEED = [0.0, 300.0, 700.0, 1200.0, 2000.0]
GRID_FREQ = [0.0, 400.0, 900.0, 1500.0]


def _grid(base, rng, spread):
    """A speed x frequency table around `base`, not monotone (so PCHIP's limiter acts)."""
    return [[float(base * (1 + spread * rng.uniform(-1, 1))) for _ in GRID_FREQ] for _ in GRID_SPEED]


def rotor_grid_tables():
    rng = np.random.default_rng(20261219)
    seal = dict(kxx=_grid(4e5, rng, 0.5), kyy=_grid(5e5, rng, 0.5), kxy=_grid(1e5, rng, 1.0),
                kyx=_grid(-1e5, rng, 1.0), cxx=_grid(300.0, rng, 0.5), cyy=_grid(350.0, rng, 0.5),
                cxy=_grid(40.0, rng, 1.0), cyx=_grid(-40.0, rng, 1.0))
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
        rs.BearingElement(n=6, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
        # a seal on a 5 x 4 speed x frequency grid (PCHIP both ways), and one linear
        rs.SealElement(n=2, speed=GRID_SPEED, frequency=GRID_FREQ, seal_leakage=0.1, **seal),
        rs.SealElement(n=4, speed=GRID_SPEED[:3], frequency=GRID_FREQ[:2], interpolation="linear",
                       kxx=[[2e5, 3e5], [2.5e5, 4e5], [3e5, 3.5e5]], cxx=[[50.0, 80.0], [60.0, 90.0], [70.0, 75.0]]),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


def rotor_added_mass():
    bearings = [
        # constant added mass, symmetric cross terms
        rs.BearingElement(n=0, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0, mxx=3.0, myy=4.0, mxy=0.5, myx=0.5),
        # added mass tabulated against speed with the stiffness (PCHIP)
        rs.BearingElement(n=6, speed=[0.0, 500.0, 1000.0, 2000.0], kxx=[8e5, 1e6, 1.3e6, 1.5e6],
                          cxx=[150.0, 200.0, 260.0, 300.0], mxx=[1.0, 2.0, 2.5, 3.0], myy=[1.5, 2.2, 2.6, 4.0]),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


def rotor_axial_torque():
    mat = steel()
    # tension, compression and torque on different elements (buckling near 2.8e5 N and
    # 2.7e5 N*m for this shaft pinned at its ends)
    loads = [(2e5, 0.0), (2e5, 3e4), (-5e4, 3e4), (-5e4, 0.0), (0.0, -2e4), (1e5, 1e4)]
    shaft = [rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=mat, axial_force=p, torque=t) for p, t in loads]
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
        rs.BearingElement(n=6, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
    ]
    return rs.Rotor(shaft, two_disks(), bearings)


def rotor_flags():
    mat = steel()
    L, od = 0.25, 0.05
    shaft = [
        rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat, shear_effects=False),
        rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat, rotary_inertia=False),
        rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat, gyroscopic=False),
        rs.ShaftElement(
            L=L,
            idl=0.0,
            odl=od,
            material=mat,
            shear_effects=False,
            rotary_inertia=False,
            gyroscopic=False,
        ),
        rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat, shear_method_calc="hutchinson"),
        rs.ShaftElement(L=L, idl=0.0, odl=od, material=mat),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
        rs.BearingElement(n=6, kxx=1e6, kyy=1.2e6, cxx=200.0, cyy=300.0),
    ]
    return rs.Rotor(shaft, two_disks(), bearings)


def rotor_free_free():
    mat = steel()
    disks = [rs.DiskElement.from_geometry(n=2, material=mat, width=0.07, i_d=0.05, o_d=0.28)]
    return rs.Rotor(cylindrical_shaft(), disks, [])


def rotor_linked_support():
    # ROSS's support pattern: shaft node -> bearing with n_link -> off-shaft
    # node carrying a PointMass -> bearing to ground.
    bearings = [
        rs.BearingElement(n=0, n_link=7, kxx=1e7, cxx=500.0),
        rs.BearingElement(n=6, n_link=8, kxx=1e7, cxx=500.0),
        rs.BearingElement(n=7, kxx=2e6, kyy=3e6, cxx=200.0),
        rs.BearingElement(n=8, kxx=2e6, kyy=3e6, cxx=200.0),
    ]
    # mz must be given with mx/my: PointMass sets mz=0 when mx or my is given
    # without it, which makes M singular in the 6-DOF model.
    point_masses = [rs.PointMass(n=7, mx=15.0, my=25.0, mz=20.0), rs.PointMass(n=8, m=20.0)]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings, point_mass_elements=point_masses)


def rotor_shaft_damping():
    # element-level proportional damping: C_e = alpha*M_e + beta*K_e
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, cxx=0.0),
        rs.BearingElement(n=6, kxx=1e6, cxx=0.0),
    ]
    return rs.Rotor(cylindrical_shaft(alpha=1.0, beta=1e-5), two_disks(), bearings)


def rotor_modal_damping():
    # ROSS's modal damping (_compute_modal_damping): ratios by place in the combined list of
    # lateral, axial and torsional modes of M(0)^-1 K(0); an axial bearing stiffness puts the
    # axial mode (96.5 rad/s) between the lateral ones, the first torsional mode (650 rad/s)
    # too; the torsional rigid-body mode is below 1 rpm (undamped, not counted)
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=0.8e6, kzz=1e6, cxx=0.0),
        rs.BearingElement(n=6, kxx=1.1e6, kyy=0.7e6, cxx=0.0),
    ]
    return rs.Rotor(
        cylindrical_shaft(), two_disks(), bearings,
        modal_damping_ratio=[0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08],
        default_damping_ratio=0.005,
    )


def rotor_modal_damping_added_mass():
    # modal_damping with bearing added mass (constant, and tabulated against speed), and an
    # axial added mass: ROSS's M(0) holds them, so its modes and its modal C0 do
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=0.8e6, kzz=1e6, cxx=0.0, mxx=3.0, myy=4.0, mzz=2.0),
        rs.BearingElement(n=6, speed=[0.0, 500.0, 1000.0], kxx=[1.1e6, 1.2e6, 1.4e6], kyy=[0.7e6, 0.8e6, 0.9e6],
                          cxx=[0.0, 0.0, 0.0], mxx=[1.0, 2.0, 2.5], myy=[1.5, 2.2, 2.6]),
    ]
    return rs.Rotor(
        cylindrical_shaft(), two_disks(), bearings,
        modal_damping_ratio=[0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08],
        default_damping_ratio=0.005,
    )


def rotor_unsupported_ball():
    bearings = [
        rs.BallBearingElement(n=0, n_balls=8, d_balls=0.03, fs=500.0, alpha=math.pi / 6),
        rs.BearingElement(n=6, kxx=1e6, cxx=0.0),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


def coupling_between_shafts(**kw):
    """Two shafts (3 x 0.2 m D50, 3 x 0.2 m D40) joined by a flexible coupling at n = 3."""
    mat = steel()
    shaft = [rs.ShaftElement(L=0.2, idl=0.0, odl=0.05, material=mat, n=i) for i in range(3)]
    shaft.append(
        rs.CouplingElement(
            # Id_l given, Id_r defaulted (ROSS: Ip_r/2); unequal x/y; axial and torsional
            # terms too (not modelled laterally)
            m_l=3.0, m_r=2.5, Ip_l=0.012, Ip_r=0.009, Id_l=0.008,
            kt_x=5e7, kt_y=3e7, kt_z=1e8, kr_x=4e4, kr_y=2.5e4, kr_z=1e5,
            ct_x=200.0, ct_y=150.0, ct_z=50.0, cr_x=5.0, cr_y=3.0, cr_z=1.0,
            L=0.08, o_d=0.12, n=3, **kw,
        )
    )
    shaft += [rs.ShaftElement(L=0.2, idl=0.0, odl=0.04, material=mat, n=i) for i in range(4, 7)]
    disks = [
        rs.DiskElement.from_geometry(n=1, material=mat, width=0.05, i_d=0.05, o_d=0.25),
        rs.DiskElement(n=6, m=8.0, Id=0.03, Ip=0.05),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=2e6, kyy=1.5e6, cxx=300.0),
        rs.BearingElement(n=2, kxx=2e6, kyy=1.5e6, cxx=300.0),
        rs.BearingElement(n=5, kxx=1e6, kyy=1.2e6, cxx=200.0),
        rs.BearingElement(n=7, kxx=1e6, kyy=1.2e6, cxx=200.0),
    ]
    return shaft, disks, bearings


def rotor_coupling():
    return rs.Rotor(*coupling_between_shafts())


def rotor_coupling_rotor_damping():
    # rotor-level alpha/beta with element damping (shaft alpha/beta, coupling dampers): ROSS
    # warns and uses C0 = alpha*M0 + beta*K0 alone (M0, K0 with the coupling's hubs and springs)
    shaft, disks, bearings = coupling_between_shafts()
    shaft[0] = rs.ShaftElement(L=0.2, idl=0.0, odl=0.05, material=steel(), n=0, alpha=3.0, beta=1e-4)
    return rs.Rotor(shaft, disks, bearings, alpha=0.5, beta=2e-5)


def rotor_magnetic_as_bearing():
    # A MagneticBearingElement is saved as "BearingElement_Magnetic Bearing 0"
    # (its controller_transfer_function argument is not an attribute, so
    # BearingElement.save() falls back to the base-class name) with extra
    # keys g0, i0, ag, nw, kp_pid, ... and a `frequency` table.
    bearings = [
        rs.MagneticBearingElement(
            n=0, g0=1e-3, i0=1.0, ag=1e-4, nw=200, k_amp=1.0, k_sense=1e4,
            kp_pid=2.0, kd_pid=2e-3, frequency=[10.0, 100.0, 500.0, 1000.0, 2000.0],
        ),
        rs.BearingElement(n=6, kxx=1e6, cxx=0.0),
    ]
    return rs.Rotor(cylindrical_shaft(), two_disks(), bearings)


ROTORS = {
    # name: (builder, speeds or None (no modes file), description)
    "cylindrical": (
        rotor_cylindrical,
        BASE_SPEEDS,
        "6 x 0.25 m solid D0.05 steel shaft, disks (from_geometry) at nodes 2 and 4, "
        "bearings kxx=1e6 kyy=0.8e6 c=0 at nodes 0 and 6",
    ),
    "conical": (
        rotor_conical,
        BASE_SPEEDS,
        "7 elements: cylindrical/conical, solid/hollow (incl. idl != idr), disk (m, Id, Ip) "
        "at 3, hollow disk from_geometry at 5, isotropic bearings k=5e6 c=1e3 at nodes 1 "
        "and 7 (node 0 overhung)",
    ),
    "speed_dependent": (
        rotor_speed_dependent,
        BASE_SPEEDS + [50.0, 200.0, 750.0, 1000.0, 1234.5, 2000.0],
        "cylindrical shaft+disks; bearing 0 tabulated on `frequency`, bearing 1 on "
        "`speed` (same 6-point table, pchip), SealElement at node 3 with a 5-point "
        "`frequency` table and interpolation='linear'",
    ),
    "grid_tables": (
        rotor_grid_tables,
        BASE_SPEEDS + [150.0, 650.0, 1750.0, 2600.0],
        "cylindrical shaft+disks; SealElement at node 2 on a 5 x 4 speed x frequency grid "
        "(pchip, random values), SealElement at node 4 on a 3 x 2 grid (linear); evaluated "
        "at frequency = speed as run_modal does; 2600 rad/s extrapolates",
    ),
    "added_mass": (
        rotor_added_mass,
        BASE_SPEEDS + [250.0, 1500.0, 2500.0],
        "cylindrical shaft+disks; bearing 0 with constant mxx=3 myy=4 mxy=myx=0.5 kg, bearing 6 "
        "with mxx, myy, kxx, cxx tabulated against speed (pchip)",
    ),
    "axial_torque": (
        rotor_axial_torque,
        BASE_SPEEDS,
        "cylindrical shaft, element axial_force/torque (N, N*m): (2e5,0) (2e5,3e4) (-5e4,3e4) "
        "(-5e4,0) (0,-2e4) (1e5,1e4); anisotropic damped bearings",
    ),
    "flags": (
        rotor_flags,
        BASE_SPEEDS,
        "elements: 0 shear_effects=False, 1 rotary_inertia=False, 2 gyroscopic=False, "
        "3 all three False, 4 shear_method_calc='hutchinson', 5 default; damped bearings",
    ),
    "free_free": (
        rotor_free_free,
        BASE_SPEEDS,
        "cylindrical shaft, one disk at node 2, no bearings (rigid-body modes filtered)",
    ),
    "linked_support": (
        rotor_linked_support,
        BASE_SPEEDS,
        "cylindrical shaft+disks; bearings n=0->n_link=7 and n=6->n_link=8, PointMass "
        "mx=15 my=25 mz=20 at off-shaft node 7 and m=20 at 8, support bearings to ground at 7 and 8",
    ),
    "shaft_damping": (
        rotor_shaft_damping,
        BASE_SPEEDS,
        "cylindrical shaft with element alpha=1.0, beta=1e-5 (C_e = alpha M_e + beta K_e)",
    ),
    "modal_damping": (
        rotor_modal_damping,
        BASE_SPEEDS,
        "cylindrical shaft+disks, bearings kxx 1e6/1.1e6, kyy 0.8e6/0.7e6, kzz 1e6 on bearing "
        "0, no bearing damping; modal_damping_ratio = [0.01 ... 0.08], default_damping_ratio "
        "= 0.005 (ROSS's C0 from the modes of M(0)^-1 K(0), lateral, axial and torsional "
        "sorted together)",
    ),
    "modal_damping_added_mass": (
        rotor_modal_damping_added_mass,
        BASE_SPEEDS,
        "modal_damping with bearing added mass: mxx 3, myy 4, mzz 2 kg on bearing 0, mxx/myy "
        "tabulated against speed with kxx/kyy on bearing 6 (ROSS's M(0) and modal C0 hold them)",
    ),
    "unsupported": (
        rotor_unsupported_ball,
        None,
        "cylindrical shaft+disks, BallBearingElement at node 0 (section "
        "'BallBearingElement_Ball Bearing 0'), plain bearing at node 6",
    ),
    "magnetic_as_bearing": (
        rotor_magnetic_as_bearing,
        None,
        "MagneticBearingElement at node 0: saved as section 'BearingElement_Magnetic "
        "Bearing 0' with extra AMB keys and a 5-point `frequency` table",
    ),
    "coupling": (
        rotor_coupling,
        BASE_SPEEDS,
        "two shafts (3 x 0.2 m D50 with a disk at 1, 3 x 0.2 m D40 with a disk at 6) joined "
        "by a CouplingElement at n=3: m 3.0/2.5 kg, Ip 0.012/0.009, Id_l 0.008 given, Id_r "
        "defaulted (Ip_r/2), kt 5e7/3e7, kr 4e4/2.5e4, ct 200/150, cr 5/3 (x/y), axial and "
        "torsional terms; anisotropic damped bearings at 0, 2, 5, 7",
    ),
    "coupling_rotor_damping": (
        rotor_coupling_rotor_damping,
        BASE_SPEEDS,
        "coupling.toml with rotor alpha=0.5, beta=2e-5 and element alpha=3, beta=1e-4 on "
        "shaft element 0: ROSS uses the rotor-level C0 = alpha*M0 + beta*K0 alone, dropping "
        "the element's and the coupling's damping",
    ),
}


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------


def fnum(x):
    """Float for JSON (full repr precision); non-finite -> None."""
    x = float(x)
    return x if math.isfinite(x) else None


def matrix(a):
    return [[fnum(v) for v in row] for row in np.asarray(a, dtype=float)]


def dof_groups(rotor):
    """Global DOF index -> 'lateral' | 'axial' | 'torsional' (from dof_global_index)."""
    group = {}
    for elm in rotor.elements:
        for key, idx in elm.dof_global_index.items():
            letter = key.split("_")[0]
            g = {"x": "lateral", "y": "lateral", "alpha": "lateral", "beta": "lateral",
                 "z": "axial", "theta": "torsional"}[letter]
            if group.setdefault(int(idx), g) != g:
                raise RuntimeError(f"inconsistent DOF group at {idx}")
    if sorted(group) != list(range(rotor.ndof)):
        raise RuntimeError("DOF map does not cover 0..ndof-1")
    return np.array([group[i] for i in range(rotor.ndof)])


def lateral_only_eigs(rotor, speed, lat):
    """Eigenvalues of the lateral-only (4-DOF/node) model, same formulation as ROSS."""
    ix = np.ix_(lat, lat)
    M = rotor.M(speed, speed)[ix]
    K = rotor.K(speed, speed)[ix]
    C = rotor.C(speed, speed)[ix]
    G = rotor.G()[ix]
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [la.solve(-M, K), la.solve(-M, C + speed * G)]])
    ev = la.eigvals(A)
    ev = ev[np.abs(ev) > 1e-1]
    ev = ev[np.round(ev.imag, 10) > 0]
    return np.sort(np.abs(ev))


def modal_at(rotor, speed, groups, n_keep=N_LATERAL):
    lat = np.where(groups == "lateral")[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # table-extrapolation warnings
        modal = rotor.run_modal(speed, num_modes=2 * rotor.ndof, sparse=False)
        M = rotor.M(speed, speed)
    whirl = modal.whirl_direction()
    modes = []
    n_disagree = 0
    for i in range(len(modal.wn)):
        if not modal.wd[i] > 0:
            continue  # only the positive-wd half (overdamped/negative ones skipped)
        v = modal.evectors[: rotor.ndof, i]
        e = np.real(np.conj(v) * (M @ v))
        frac = {g: e[groups == g].sum() / e.sum() for g in ("lateral", "axial", "torsional")}
        is_lat = frac["lateral"] > 0.5
        if is_lat != (modal.shapes[i].mode_type == "Lateral"):
            n_disagree += 1
        if is_lat:
            modes.append(
                dict(
                    wn_rad_s=fnum(modal.wn[i]),
                    wd_rad_s=fnum(modal.wd[i]),
                    log_dec=fnum(modal.log_dec[i]),
                    damping_ratio=fnum(modal.damping_ratio[i]),
                    whirl=str(whirl[i]),
                )
            )
    modes.sort(key=lambda m: m["wn_rad_s"])
    if len(modes) < n_keep:
        raise RuntimeError(f"only {len(modes)} lateral modes at speed {speed}")
    # cross-check: the lateral-only reduced model gives the same eigenvalues
    ref = lateral_only_eigs(rotor, speed, lat)[:n_keep]
    got = np.array([m["wn_rad_s"] for m in modes[:n_keep]])
    rel = float(np.max(np.abs(got - ref) / ref))
    return modes[:n_keep], n_disagree, rel


def coefficients_at(rotor, speed):
    out = {}
    for b in rotor.bearing_elements:
        K = np.asarray(b.K(speed, speed), dtype=float)
        C = np.asarray(b.C(speed, speed), dtype=float)
        out[b.tag] = dict(
            kxx=fnum(K[0, 0]), kxy=fnum(K[0, 1]), kyx=fnum(K[1, 0]), kyy=fnum(K[1, 1]),
            cxx=fnum(C[0, 0]), cxy=fnum(C[0, 1]), cyx=fnum(C[1, 0]), cyy=fnum(C[1, 1]),
        )
    return out


def meta():
    return dict(
        ross_version=rs.__version__,
        python=platform.python_version(),
        numpy=np.__version__,
        scipy=scipy.__version__,
        generator="tools/ross/make_fixtures.py",
        command=COMMAND,
    )


def element_properties(el):
    keys = ["L", "idl", "odl", "idr", "odr", "A_l", "A_r", "A", "Ie_l", "Ie_r", "Ie",
            "a1", "a2", "b1", "b2", "gama", "delta", "phi", "m", "volume", "beam_cg", "Im"]
    p = {k: fnum(getattr(el, k)) for k in keys}
    p["kappa"] = fnum(el.kappa) if hasattr(el, "kappa") else None
    p["shear_effects"] = bool(el.shear_effects)
    p["rotary_inertia"] = bool(el.rotary_inertia)
    p["gyroscopic"] = bool(el.gyroscopic)
    p["shear_method_calc"] = el.shear_method_calc
    p["material"] = dict(rho=el.material.rho, E=el.material.E, G_s=el.material.G_s,
                         Poisson=el.material.Poisson)
    return p


def write_element_matrices(out):
    mat = steel()
    elements = {
        "cylindrical": rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=mat),
        "conical_hollow": rs.ShaftElement(
            L=0.25, idl=0.03, odl=0.09, idr=0.04, odr=0.12, material=mat
        ),
        "conical_solid_no_shear": rs.ShaftElement(
            L=0.20, idl=0.0, odl=0.06, idr=0.0, odr=0.09, material=mat, shear_effects=False
        ),
        "cylindrical_no_rotary_inertia": rs.ShaftElement(
            L=0.25, idl=0.0, odl=0.05, material=mat, rotary_inertia=False
        ),
        "cylindrical_hollow_hutchinson": rs.ShaftElement(
            L=0.15, idl=0.03, odl=0.09, material=mat, shear_method_calc="hutchinson"
        ),
    }
    ix = np.ix_(LATERAL_ELEMENT_IDX, LATERAL_ELEMENT_IDX)
    data = dict(
        meta(),
        dof_order=["x0", "y0", "alpha0", "beta0", "x1", "y1", "alpha1", "beta1"],
        ross_local_indices=LATERAL_ELEMENT_IDX,
        note="Rows/cols of ShaftElement.M(), .K(), .G() (12x12, local order "
        "x,y,z,alpha,beta,theta per node) at ross_local_indices. G is the matrix "
        "that ROSS multiplies by the speed: M q'' + (C + speed*G) q' + K q = F.",
        elements={},
    )
    for name, el in elements.items():
        data["elements"][name] = dict(
            properties=element_properties(el),
            M=matrix(el.M()[ix]),
            K=matrix(el.K()[ix]),
            G=matrix(el.G()[ix]),
        )
    (out / "element_matrices.json").write_text(json.dumps(data, indent=1) + "\n")


def write_global_matrices(out, rotor, name):
    groups = dof_groups(rotor)
    lat = np.where(groups == "lateral")[0]
    ix = np.ix_(lat, lat)
    order = []
    for node in rotor.nodes:
        order += [f"x{node}", f"y{node}", f"alpha{node}", f"beta{node}"]
    assert list(lat) == [6 * n + k for n in rotor.nodes for k in (0, 1, 3, 4)]
    data = dict(
        meta(),
        rotor=f"{name}.toml",
        speed_rad_s=0.0,
        dof_order=order,
        ross_global_indices=[int(i) for i in lat],
        note="Global Rotor.M(0), Rotor.K(0) (bearings included), Rotor.G() restricted "
        "to the lateral DOFs (global index 6*node + [0,1,3,4]).",
        M=matrix(rotor.M(0.0, 0.0)[ix]),
        K=matrix(rotor.K(0.0, 0.0)[ix]),
        G=matrix(rotor.G()[ix]),
    )
    (out / f"{name}.matrices.json").write_text(json.dumps(data, indent=None) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("names", nargs="*", help="only these fixtures (default: all)")
    args = ap.parse_args()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)

    ok = True
    for name, (build, speeds, desc) in ROTORS.items():
        if args.names and name not in args.names:
            continue
        path = out / f"{name}.toml"
        path.unlink(missing_ok=True)  # Element.save() merges into an existing file
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            built = build()
            built.save(path)
            rotor = rs.Rotor.load(path)
        sections = [k for k in rs.utils.load_data(path) if k not in ("parameters", "ross_version")]
        classes = sorted({k.split("_")[0] for k in sections})
        print(f"{name}.toml: {path.stat().st_size} B, classes {classes}")
        if speeds is None:
            continue
        groups = dof_groups(rotor)
        results = []
        for s in speeds:
            modes, n_disagree, rel = modal_at(rotor, s, groups)
            # also check the rotor built in memory gives the same numbers as the loaded one
            modes_built, _, _ = modal_at(built, s, dof_groups(built))
            rt = max(abs(a["wn_rad_s"] - b["wn_rad_s"]) / a["wn_rad_s"]
                     for a, b in zip(modes, modes_built, strict=True))
            entry = dict(speed_rad_s=float(s), modes=modes)
            if name == "speed_dependent":
                entry["coefficients"] = coefficients_at(rotor, s)
            results.append(entry)
            flag = "" if (n_disagree == 0 and rel < 1e-8 and rt < 1e-12) else "  <-- CHECK"
            if flag:
                ok = False
            print(f"  speed {s:7.1f}: wn[:4]={[round(m['wn_rad_s'], 3) for m in modes[:4]]} "
                  f"ross/energy disagreements={n_disagree} lateral-only rel={rel:.1e} "
                  f"load-roundtrip rel={rt:.1e}{flag}")
        data = dict(
            meta(),
            rotor=f"{name}.toml",
            description=desc,
            modal_call="Rotor.load(toml).run_modal(speed, num_modes=2*ndof, sparse=False)",
            selection="lateral modes only (M-weighted energy in x,y,alpha,beta DOFs > 0.5; "
            "agrees with ROSS Shape.mode_type=='Lateral'), wd > 0 only, sorted by wn, "
            f"first {N_LATERAL}",
            units=dict(wn_rad_s="rad/s", wd_rad_s="rad/s", speed_rad_s="rad/s",
                       coefficients="N/m, N*s/m"),
            notes=[
                "log_dec/damping_ratio of undamped modes are eigen-solver noise (~1e-12): "
                "compare with an absolute tolerance",
                "whirl is ROSS's Shape.whirl (Forward/Backward/Mixed, from the x/y phase at "
                "every node); it is arbitrary at speed 0 and for degenerate (isotropic) pairs",
                "modes that ROSS would report as Axial/Torsional are omitted; the lateral "
                "eigenvalues equal those of the 4-DOF/node lateral-only model",
            ],
            ndof_ross=int(rotor.ndof),
            speeds=results,
        )
        (out / f"{name}.modes.json").write_text(json.dumps(data, indent=1) + "\n")

    write_element_matrices(out)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        write_global_matrices(out, rs.Rotor.load(out / "cylindrical.toml"), "cylindrical")
    print("wrote", out)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
