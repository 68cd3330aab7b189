"""Codes and slots shared by the scheme kernels and the driver (arrays only): the rows and
slots of ``kernel_arrays.py``'s groups that every scheme, EULER included, reads alike."""

from __future__ import annotations

# ---------------------------------------------------------------- kernel status (after layout's)
STATUS_STEP_TOO_SMALL = 10  # the adaptive step fell to PAS_MINI before INST_FIN (layout: 0..4)

# ---------------------------------------------------------------- progress (int64)
P_STEPS = 0  # accepted steps
P_STARTED = 1  # 1 once the initial state is archived
P_REJECTED = 2  # rejected attempts (adaptive schemes)
P_EVALUATIONS = 3  # evaluations of the accelerations (force evaluations)
P_DONE = 4  # 1 when INST_FIN is reached (and, for ADAPT, the archive is filled)
P_QUIET = 5  # ADAPT: consecutive quiet steps (npas)
P_SLOTS = 6  # ADAPT: archive slots filled so far
P_FORCED = 7  # ADAPT: steps accepted after NMAX_ITER_PAS reductions
P_RESUME = 8  # EULER: 0 for a fresh step, 1 + k when a call paused after k fixed-point
# iterations of the step (its evaluation budget spent), resumed there by the next call
P_STABLE = 9  # ADAPT of the 2015 driver: its step-growth counter (stabstep, starts at 1)
N_PROGRESS = 10

# ---------------------------------------------------------------- float state (State.clock)
T_NOW = 0  # current instant
T_DT1 = 1  # previous step (ADAPT)
T_DT2 = 2  # next step to try
T_ARCH = 3  # next archive instant (ADAPT)
N_TIME = 4

# ---------------------------------------------------------------- NEWMARK paths
NEWMARK_DIAG_MODAL = 0
NEWMARK_DIAG_MATRIX = 1
NEWMARK_FULL = 2
NEWMARK_FULL_ROTOR = 3  # full path with C̃(t) = C + Ω(t)G, K̃(t) = K + Ω̇(t)K_G (rotor.py)

# ---------------------------------------------------------------- NEWMARK matrices (mats[k])
NM_S_INV = 0  # inverse of the effective matrix Ŝ
NM_C = 1  # diagonal path with MATR_AMOR: C; full path: P4
NM_P5 = 2
NM_P6 = 3
NM_M_INV = 4  # full path: M⁻¹ (initial acceleration)
NM_K = 5
NM_C0 = 6  # damping of the initial acceleration: D·M (modal) or C
N_NM_MATS = 7
NM_MASS = 7  # rotor path: M, C, G, K_G (Ŝ is rebuilt each step in NM_S_INV)
NM_DAMP = 8
NM_GYRO = 9
NM_RIGY = 10
N_NM_ROTOR_MATS = 11

# ---------------------------------------------------------------- coefficient rows coef[k]
C_MASS = 0  # m_i (diagonals)
C_STIFF = 1  # k_i
C_DAMP = 2  # c_i = 2 ξ_i ω_i (per unit mass), modal damping
C_OMEGA2 = 3  # ω_i² = |k_i/m_i|
N_COEF = 4

# ---------------------------------------------------------------- real parameters (rparams)
R_A0 = 0  # NEWMARK a0..a7
R_DTMAX = 8  # adaptive: PAS_MAXI (ADAPT: default T_s/20; RK: inf unless given)
R_DTMIN = 9
R_CMP = 10  # COEF_MULT_PAS
R_CDP = 11  # COEF_DIVI_PAS
R_NPER = 12  # NB_POIN_PERIODE
R_DTARCH = 13
R_TFIN = 14
R_TOL = 15  # RUNGE_KUTTA TOLERANCE
N_REAL = 16
R_SPEEDS = N_REAL  # rotor path: (Ω, Ω̇) at t0 then at each step's end, appended here
R_INSTANTS = N_REAL  # the 2015 driver's DEVOGE and ADAPT: its archive instants, appended here

# ---------------------------------------------------------------- integer parameters (iparams)
I_PATH = 0  # NEWMARK path
I_NRMAX = 1  # NMAX_ITER_PAS
I_VMIN_MAXI = 2  # VITE_MIN='MAXI'
I_ORDER1 = 3  # ADAPT_ORDRE1
I_SLOTS = 4  # ADAPT: number of archive slots
I_RK54 = 5  # 1: RUNGE_KUTTA_54, 0: RUNGE_KUTTA_32
I_CAP = 6  # RK: PAS_MAXI was given; 2015 driver: its adaptive flag (C4)
I_DRIVER_2015 = 7  # 1: the 2015 driver's semantics (NEWMARK: load of the step start)
N_INT = 8

# ---------------------------------------------------------------- work rows (Workspace.vectors[k])
W_Q2 = 0
W_V2 = 1
W_VP2 = 2
W_A2 = 3
W_VP = 4  # ADAPT: predicted velocity of the current state
W_VMIN = 5  # ADAPT: reference velocities
W_F = 6  # loads
W_T1 = 7
W_T2 = 8
W_KQ = 9  # RK: 7 rows of displacement slopes, then 7 rows of velocity slopes
W_KV = 16
N_WORK = 23
