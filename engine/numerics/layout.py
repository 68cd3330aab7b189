"""Integer codes and column numbers shared by the Python side and the kernels.

Kernels only see arrays: an obstacle type is a code, a choc's parameters are a row
of a float table, its evolving state another row. Keeping every code and column here
lets the packing code (``problem.py``) and the kernels (``forces.py``,
``evaluation.py``, ``schemes/*.py``) agree without magic numbers.
"""

from __future__ import annotations

# ---------------------------------------------------------------- obstacle types
PLAN_Y = 0
PLAN_Z = 1
CERCLE = 2
BI_PLAN_Y = 3
BI_PLAN_Z = 4
BI_CERCLE = 5

OBSTACLE_CODES = {
    "PLAN_Y": PLAN_Y,
    "PLAN_Z": PLAN_Z,
    "CERCLE": CERCLE,
    "BI_PLAN_Y": BI_PLAN_Y,
    "BI_PLAN_Z": BI_PLAN_Z,
    "BI_CERCLE": BI_CERCLE,
}
TWO_NODE_OBSTACLES = ("BI_PLAN_Y", "BI_PLAN_Z", "BI_CERCLE")

# ---------------------------------------------------------------- prolongations
PROL_CONSTANT = 0
PROL_LINEAIRE = 1
PROL_EXCLU = 2
PROLONGATION_CODES = {"CONSTANT": PROL_CONSTANT, "LINEAIRE": PROL_LINEAIRE, "EXCLU": PROL_EXCLU}

# ---------------------------------------------------------------- excitation kinds
EXC_CONSTANT = 0  # COEF_MULT
EXC_FUNCTION = 1  # FONC_MULT (tabulated, linear interpolation) times the coefficient
EXC_FORMULA = 2  # FONC_MULT a FORMULE of INST: a postfix program (formula.py) times it

# ---------------------------------------------------------------- excitation table (int)
E_KIND = 0
E_START = 1  # first index of the function's points in the abscissae/ordinates arrays
E_STOP = 2  # (a formula: of its operations in the program arrays)
E_LEFT = 3  # PROL_GAUCHE code
E_RIGHT = 4  # PROL_DROITE code
N_EXC = 5

# ---------------------------------------------------------------- modal arrays
MATRICES_DIAGONAL = 0  # ``full``: diagonal storage (modal_diag only)
MATRICES_FULL = 1  # full (PLEIN) matrices with off-diagonal terms: modal_full, n² per solve
MATRICES_FULL_DIAGONAL = 2  # full storage whose M⁻¹, K, C are in fact diagonal: O(n) per solve
M_MASS = 0  # modal_diag rows: mass, stiffness, damping; modal_full: inverse mass, K, C
M_STIFFNESS = 1
M_DAMPING = 2

# ---------------------------------------------------------------- choc geometry rows (nc, 6, 3)
G_FRAME = 0  # rows 0..2: the frame P (rows = local axes in global axes)
G_X1 = 3  # mesh coordinates of node 1
G_X2 = 4  # mesh coordinates of node 2
G_ORIGIN = 5  # ORIG_OBST
# rows 6..11: the support motion at the choc's nodes (MULT_APPUI, seismic.md): node 1's
# displacement, velocity, acceleration, then node 2's, in global axes; written by the
# load evaluation at its instant (zero without support motion)
G_DRIVE = 6
N_GEOMETRY = 12

# ---------------------------------------------------------------- choc flags (int table)
F_TYPE = 0
F_TWO_NODES = 1
F_FLUID = 2
F_FRICTION = 3  # 0: none, 1: Coulomb in the tangent plane, FRICTION_T1_ONLY: along t1
F_NODE2_MOVES = 4  # node 2 has a non-zero modal displacement (else its terms are skipped)
F_LAW = 5  # the link's law (LAW_*): CHOC, FLAMBAGE or ANTI_SISM (links/__init__.py)
N_FLAGS = 6

FRICTION_T1_ONLY = 2  # UNIDIRECTIONNEL='OUI' (2016): no friction along t2 (local x)

# ---------------------------------------------------------------- link laws (flag F_LAW)
LAW_CHOC = 0
LAW_FLAMBAGE = 1
LAW_ANTI_SISM = 2

# ---------------------------------------------------------------- choc parameters (float table)
P_JEU = 0
P_DIST1 = 1
P_DIST2 = 2
P_SIGN_Y = 3  # sign of y2 - y1 in the mesh configuration (BI_PLAN_Y)
P_SIGN_Z = 4  # sign of z2 - z1 in the mesh configuration (BI_PLAN_Z)
P_KN = 5
P_CN = 6
P_KT = 7
P_CT = 8
P_MU = 9
P_ALPHA = 10
P_BETA = 11
P_CHI = 12
P_DELTA = 13
P_MU_STAT = 14  # static Coulomb coefficient (the stick threshold; = P_MU for COULOMB)
P_CRUSH_INIT = 15  # FLAMBAGE: the crush DEFPLA of the initial state (ETAT_INIT / RESULTAT)
P_FNOR_CRIT = 16  # FLAMBAGE: buckling force F_c (RIGI_NOR is P_KN)
P_FNOR_POST = 17  # FLAMBAGE: post-buckling plateau force F_p
P_KN_POST = 18  # FLAMBAGE: post-buckling stiffness k_p
P_K1 = 19  # ANTI_SISM: RIGI_K1, RIGI_K2, SEUIL_FX, C, PUIS_ALPHA, DX_MAX
P_K2 = 20
P_FY = 21
P_C = 22
P_EXPONENT = 23
P_XMAX = 24
N_PARAMS = 25

# ---------------------------------------------------------------- choc state (float table)
S_IN_LAYER = 0  # 1.0 while the choc is inside its boundary layer
S_LAYER = 1  # frozen boundary-layer thickness CL (0 outside the layer)
S_STICK = 2  # 1.0 while the tangential contact sticks
S_ANCHOR = 3  # 3 columns: relative local position where sticking started
S_VT_PREV = 6  # 2 columns: tangential velocity at the previous accepted evaluation
S_PRELOAD = 8  # 2 columns: the last sliding force (t1, t2), the stick spring's preload
S_CRUSH = 10  # FLAMBAGE: cumulative crush DEFPLA of the save array the scheme passes
N_STATE = 11

# ---------------------------------------------------------------- choc archive (float table)
O_FORCE_NORMAL = 0  # fluid force + contact force (normal, signed like the normal)
O_DISTANCE = 1
O_VELOCITY_NORMAL = 2
O_FORCE_LOCAL = 3  # 3 columns: local x, y, z components of the total force on node 1
O_FORCE_TANG = 6  # 2 columns: friction force along t1, t2 (0 without friction/contact)
O_VELOCITY_TANG = 8  # 2 columns: relative tangential velocity along t1, t2
O_POSITION_1 = 10  # 3 columns: node 1 in the obstacle frame, from the obstacle origin
O_POSITION_2 = 13  # 3 columns: node 2 likewise (0 for a single-node obstacle)
O_STICK = 16  # 1.0 while the tangential contact sticks (adherence)
O_CONTACT = 17  # 1.0 while in contact (dry contact, or inside the fluid boundary layer)
O_CRUSH = 18  # FLAMBAGE crush DEFPLA (the reference's VINT; 0 for the other laws)
N_OUT = 19

# ---------------------------------------------------------------- relations (RELA_EFFO_*)
REL_DEPL = 0  # RELA_EFFO_DEPL: the law of the displacement
REL_VITE = 1  # RELA_EFFO_VITE: the law of the velocity
R_KIND = 0  # relation table (int): REL_*, then an EXC_* function kind, start, stop, left, right
R_FUNCTION = 1
R_START = 2
R_STOP = 3
R_LEFT = 4
R_RIGHT = 5
N_REL = 6
REL_ROTOR = 2  # a ROTOR_FISS function (K_PHI, DK_DPHI) kept in the relations' pools
RP_ALPHA = 0  # ROTOR_FISS parameters: the rotor axis's angles, θ(0), the rotation speed
RP_BETA = 1
RP_ANGLE0 = 2
RP_SPEED = 3
N_ROTOR_PARAMS = 4
RO_VALUE = 0  # relation archive: the argument x (REDD / REVV), the nonlinear flag (REDC / REVC)
RO_FLAG = 1
N_REL_OUT = 2

# ---------------------------------------------------------------- kernel status
STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_OUT_OF_RANGE = 2
STATUS_NON_FINITE = 3
STATUS_PAUSED = 4  # the evaluation budget of one call is spent, inside a step

# ---------------------------------------------------------------- friction
SLIDE_VELOCITY_MIN = 1.0e-6  # below this tangential speed a sliding contact may stick
