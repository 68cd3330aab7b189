"""Dynamic sub-structuring, command by command, against closed forms.

The problem (substructuring.md §10.8): three unit masses between four unit springs, both
ends fixed, cut at the middle spring's ends into two copies of one 3-node sub-structure
n1 -1- n2 -1- n3 (unit masses on n2 and n3, DX blocked on n1 and n3). Left copy: CRAIGB
interface n3; right copy: CRAIGB interface n1, translated by 0.2. By hand: the fixed-
interface mode is φ = (0, 1, 0) (ω² = 2), the constraint modes ψ₁ = (0, ½, 1) and
ψ₂ = (1, ½, 0); K̂ = diag(2, ½), M̂₁ = [[1, ½], [½, 5/4]], M̂₂ = [[1, ½], [½, ¼]];
L₁ = [0, 1] = −L₂; α = 2; the assembled model is the 3-mass chain, ω² = 2 ∓ √2, 2.
"""

from __future__ import annotations

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import context, run
from support.substructures import _interface, _model, _substructure

import ressort.commands.substructuring  # noqa: F401  (registers the commands)
from ressort.base.concepts import LoadCases, NodalField
from ressort.base.substructures import SubstructuredMatrix
from ressort.commands.substructuring.gene_transient import augmented, prepare, pulsations

TWO_PI = 2.0 * np.pi


def test_craig_bampton_basis_and_macro_elements_match_the_hand_values():
    ctx = context()
    built = _model(ctx)
    left, right = built["left"], built["right"]
    dx = [built["numbering"].index(n, "DX") for n in range(3)]
    basis = left.basis
    assert basis.mode_types == ("MODE_DYN", "MODE_STA")
    assert basis.deformations == ("PROPRE", "CONTRAINT")
    assert basis.static_labels == (("N3", "DX"),)
    np.testing.assert_allclose(basis.shapes[dx, 0], [0.0, 1.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(basis.shapes[dx, 1], [0.0, 0.5, 1.0], atol=1e-14)
    np.testing.assert_allclose(right.basis.shapes[dx, 1], [1.0, 0.5, 0.0], atol=1e-14)
    np.testing.assert_allclose(left.stiffness, np.diag([2.0, 0.5]), atol=1e-14)
    np.testing.assert_allclose(left.mass, [[1.0, 0.5], [0.5, 1.25]], atol=1e-14)
    np.testing.assert_allclose(right.mass, [[1.0, 0.5], [0.5, 0.25]], atol=1e-14)
    assert basis.frequencies[1] == 0.0 and basis.mass_gene[1] == 0.0


def test_liaison_numbering_alpha_and_assembled_matrices():
    ctx = context()
    built = _model(ctx)
    liaison = built["model"].liaisons[0]
    np.testing.assert_allclose(liaison.l1, [[0.0, 1.0]], atol=1e-14)
    np.testing.assert_allclose(liaison.l2, [[0.0, -1.0]], atol=1e-14)
    gene = built["gene"]
    # [s1 | λa | s2 | λb] (§6.1)
    assert gene.owner.tolist() == [1, 1, -1, 2, 2, -2]
    k: SubstructuredMatrix = built["k"]
    assert k.conditioning == pytest.approx(2.0)
    a = 2.0
    expected = np.array([
        [2, 0, 0, 0, 0, 0], [0, 0.5, a, 0, 0, a], [0, a, -a, 0, -a, a],
        [0, 0, 0, 2, 0, 0], [0, 0, -a, 0, 0.5, -a], [0, a, a, 0, -a, -a]], dtype=float)
    np.testing.assert_allclose(k.values, expected, atol=1e-13)
    m = built["m"].values
    assert np.all(m[2] == 0.0) and np.all(m[:, 5] == 0.0)
    np.testing.assert_allclose(m[np.ix_([3, 4], [3, 4])], [[1.0, 0.5], [0.5, 0.25]])
    np.testing.assert_allclose(built["f"].values, [1.0, 0.5, 0.0, 0.0, 0.0, 0.0], atol=1e-14)


def test_modes_of_the_generalized_model_are_the_three_mass_chain():
    ctx = context()
    built = _model(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=built["k"], MATR_MASS=built["m"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    assert modes.type_name == "mode_gene"
    expected = np.sqrt([2.0 - np.sqrt(2.0), 2.0, 2.0 + np.sqrt(2.0)]) / TWO_PI
    np.testing.assert_allclose(modes.frequencies, expected, rtol=1e-12)
    modal = built["gene"].modal
    psi = modes.shapes
    assert np.allclose(np.abs(psi[modal]).max(axis=0), 1.0)  # +1 over the modal rows
    np.testing.assert_allclose(psi[2], psi[5], atol=1e-12)  # λa = λb
    # the liaison holds: q(ψ₁ of S1) = q(ψ₂ of S2), the interface displacement
    np.testing.assert_allclose(psi[1], psi[4], atol=1e-12)
    # each mode satisfies the full (Lagrange) eigen-equation
    k, m = built["k"].values, built["m"].values
    residual = k @ psi - m @ psi * (TWO_PI * modes.frequencies) ** 2
    assert np.abs(residual).max() < 1e-10
    # restored on the skeleton: the chain's mode shape at the three masses
    skeleton = run("DEFI_SQUELETTE", ctx, MODELE_GENE=built["model"], SOUS_STRUC=[
        {"NOM": "S1", "TOUT": "OUI"}, {"NOM": "S2", "TOUT": "OUI"}])
    assert skeleton.node_names == [f"NO{i}" for i in range(1, 7)]
    np.testing.assert_allclose(skeleton.coords[3:, 0], [0.2, 0.3, 0.4])
    restored = run("REST_SOUS_STRUC", ctx, RESU_GENE=modes, SQUELETTE=skeleton,
                   TOUT_ORDRE="OUI")
    numbering = restored.numbering
    first = [restored.shapes[numbering.index(n, "DX"), 0] for n in (1, 2, 4)]
    np.testing.assert_allclose(np.array(first) / first[1], [1 / np.sqrt(2), 1.0, 1 / np.sqrt(2)],
                               rtol=1e-12)
    # NO3 (left copy of n3) and NO4 (right copy of n1) are the same physical node
    np.testing.assert_allclose(restored.shapes[numbering.index(2, "DX")],
                               restored.shapes[numbering.index(3, "DX")], atol=1e-12)


def test_elimination_gives_the_same_frequencies_with_an_orthonormal_kernel():
    ctx = context()
    built = _model(ctx, method="ELIMINE")
    gene = built["gene"]
    t = gene.elimination
    assert t.shape == (4, 3)
    np.testing.assert_allclose(t.T @ t, np.eye(3), atol=1e-14)
    constraint = np.array([[0.0, 1.0, 0.0, -1.0]])
    assert np.abs(constraint @ t).max() < 1e-14
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=built["k"], MATR_MASS=built["m"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    expected = np.sqrt([2.0 - np.sqrt(2.0), 2.0, 2.0 + np.sqrt(2.0)]) / TWO_PI
    np.testing.assert_allclose(modes.frequencies, expected, rtol=1e-12)


def test_augmented_mass_reproduces_the_scaled_lagrange_acceleration():
    ctx = context()
    built = _model(ctx)
    k, m = built["k"].values, built["m"].values
    lagrange = ~built["gene"].modal
    m_eff, _ = augmented(m, k, None, lagrange)
    mmax, kmax = 1.25, 2.0
    touched = lagrange[:, None] | lagrange[None, :]
    m_tmp = m + (mmax / kmax) * np.where(touched, k, 0.0)
    d = np.where(lagrange, mmax, 1.0)
    rng = np.random.default_rng(7)
    r = rng.normal(size=6)
    np.testing.assert_allclose(np.linalg.solve(m_eff, r), d * np.linalg.solve(m_tmp, d * r),
                               rtol=1e-12)
    # with a damping: C + (cmax/kmax) K_lag, the modal block untouched
    c = np.diag([0.1, 0.0, 0.0, 0.3, 0.0, 0.0])
    _, c_tmp = augmented(m, k, c, lagrange)
    np.testing.assert_allclose(c_tmp, c + (0.3 / kmax) * np.where(touched, k, 0.0))
    # the step is limited by the dynamic modes only: ω = √2 on equations 0 and 3
    np.testing.assert_allclose(pulsations(m, k, built["gene"]),
                               [np.sqrt(2.0), 0, 0, np.sqrt(2.0), 0, 0])
    # a constraint violation g = L1 q1 + L2 q2 obeys g'' = -kmax g (§10.5)
    q = np.zeros(6)
    q[1], q[4] = 1e-3, 0.0
    acceleration = np.linalg.solve(m_eff, -k @ q)
    assert acceleration[1] - acceleration[4] == pytest.approx(-kmax * 1e-3, rel=1e-12)


def test_mneal_attachment_mode_is_the_flexibility():
    """n3 free (MNEAL): the attachment mode is K⁻¹ e(n3) = (0, 1, 2) (unit springs)."""
    ctx = context()
    numbering, _, _, _, modes = _substructure(ctx, blocked=("N1",))
    interface = _interface(ctx, numbering, "FREE", "N3", kind="MNEAL")
    assert interface.static_dofs == [(2, "DX", "MNEAL")]
    basis = run("DEFI_BASE_MODALE", ctx, CLASSIQUE=[
        {"INTERF_DYNA": interface, "MODE_MECA": (modes,), "NMAX_MODE": 1}])
    dx = [numbering.index(n, "DX") for n in range(3)]
    np.testing.assert_allclose(basis.shapes[dx, 1], [0.0, 1.0, 2.0], atol=1e-13)
    assert basis.deformations[1] == "ATTACHE"


def test_bad_input_is_reported():
    ctx = context()
    built = _model(ctx)
    numbering, modes = built["numbering"], built["modes"]
    code, _, _ = error_of(lambda: run("DEFI_INTERF_DYNA", ctx, NUME_DDL=numbering, INTERFACE=[
        {"NOM": "A", "TYPE": "CRAIGB", "NOEUD": ("N3",)},
        {"NOM": "A", "TYPE": "CRAIGB", "NOEUD": ("N1",)}]))
    assert code == "E-INTERF-NAME"
    # a CRAIGB interface on a free dof couples nothing
    code, _, hint = error_of(lambda: _interface(ctx, numbering, "MID", "N2"))
    assert code == "E-INTERF-EMPTY" and "DDL_IMPO" in hint
    # the interfaces do not face each other
    code, message, _ = error_of(lambda: _model(ctx, translation=0.25))
    assert code == "E-GENE-PAIRING" and "gap" in message
    left = built["left"]
    code, _, _ = error_of(lambda: run("DEFI_MODELE_GENE", ctx, SOUS_STRUC=[
        {"NOM": "S1", "MACR_ELEM_DYNA": left}, {"NOM": "S2", "MACR_ELEM_DYNA": left}],
        LIAISON=[{"SOUS_STRUC_1": "S1", "INTERFACE_1": "NOPE", "SOUS_STRUC_2": "S2",
                  "INTERFACE_2": "RIGHT"}], VERIF=[{}]))
    assert code == "E-UNKNOWN-NAME"
    on_modes = run("NUME_DDL_GENE", ctx, BASE=modes, STOCKAGE="PLEIN")
    code, _, _ = error_of(lambda: run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=on_modes,
                                      OPTION="RIGI_GENE"))
    assert code == "E-GENE-NUMBERING"
    code, _, _ = error_of(lambda: run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=built["gene"],
                                      OPTION="AMOR_GENE"))
    assert code == "E-GENE-AMOR"
    args = {"MATR_MASS": built["m"], "MATR_RIGI": built["k"], "EXCIT": []}
    code, _, hint = error_of(lambda: prepare(args, ctx, "NEWMARK"))
    assert code == "E-GENE-SCHEME" and "EULER" in hint
    code, _, _ = error_of(lambda: prepare({**args, "CHOC": [{}]}, ctx, "EULER"))
    assert code == "E-GENE-KEYWORD"


def test_ritz_basis_concatenates_and_types_the_second_occurrence_static():
    ctx = context()
    _, stiffness, mass, _, _ = _substructure(ctx, blocked=("N1",))
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}])
    code, _, _ = error_of(lambda: run("DEFI_BASE_MODALE", ctx, RITZ=[
        {"MODE_MECA": (modes,), "NMAX_MODE": 1}, {"MODE_INTF": modes, "NMAX_MODE": 1}]))
    assert code == "E-BASE-NUME-REF"
    ritz = run("DEFI_BASE_MODALE", ctx, NUME_REF=modes.numbering, RITZ=[
        {"MODE_MECA": (modes,), "NMAX_MODE": 1}, {"MODE_INTF": modes, "NMAX_MODE": 2}])
    assert ritz.n_modes == 3 and ritz.mode_types == ("MODE_DYN", "MODE_STA", "MODE_STA")
    np.testing.assert_allclose(ritz.shapes[:, 0], modes.shapes[:, 0])
    np.testing.assert_allclose(ritz.shapes[:, 1:], modes.shapes[:, :2])
    assert ritz.frequencies[0] == modes.frequencies[0] and ritz.frequencies[1] == 0.0
    # reuse: a whole base, then one more vector
    grown = run("DEFI_BASE_MODALE", ctx, NUME_REF=modes.numbering, RITZ=[
        {"BASE_MODALE": ritz}, {"MODE_INTF": modes, "NMAX_MODE": 1}])
    assert grown.n_modes == 4 and grown.mode_types[:3] == ritz.mode_types
    # a MULT_ELAS result (CREA_RESU, sdnl105c) as MODE_INTF: its fields are static
    # vectors (MODE_STA, FREQ 0), in order; as MODE_MECA it is refused, located
    shape = NodalField(numbering=modes.numbering, values=2.0 * modes.shapes[:, 1])
    cases = LoadCases(field_name="DEPL", fields=[shape, shape], cases=["A", "A"])
    static = run("DEFI_BASE_MODALE", ctx, NUME_REF=modes.numbering, RITZ=[
        {"MODE_MECA": (modes,), "NMAX_MODE": 1}, {"MODE_INTF": cases, "NMAX_MODE": 1}])
    assert static.mode_types == ("MODE_DYN", "MODE_STA")
    np.testing.assert_allclose(static.shapes[:, 1], 2.0 * modes.shapes[:, 1])
    assert static.frequencies[1] == 0.0 and static.mass_gene[1] == 0.0
    code, _, _ = error_of(lambda: run("DEFI_BASE_MODALE", ctx, NUME_REF=modes.numbering,
                                      RITZ=[{"MODE_MECA": (cases,)}, {"MODE_INTF": modes}]))
    assert code == "E-BASE-SOURCE"


def test_complex_stiffness_assembles_with_rigi_gene_c_only():
    """A hysteretic K(1 + iη): K̂ is (1 + iη) times the real one, α = |1 + iη| · 2."""
    from ressort.base.concepts import ComplexAssembledMatrix

    ctx = context()
    built = _model(ctx)
    eta = 0.1
    lossy = ComplexAssembledMatrix(built["numbering"], sparse=built["stiffness"].sparse
                                   * (1.0 + 1j * eta))
    left = run("MACR_ELEM_DYNA", ctx, BASE_MODALE=built["left"].basis, MATR_RIGI=lossy)
    np.testing.assert_allclose(left.stiffness, (1.0 + 1j * eta) * np.diag([2.0, 0.5]),
                               atol=1e-14)
    model = run("DEFI_MODELE_GENE", ctx, SOUS_STRUC=[
        {"NOM": "S1", "MACR_ELEM_DYNA": left},
        {"NOM": "S2", "MACR_ELEM_DYNA": built["right"], "TRANS": (0.2, 0.0, 0.0)}],
        LIAISON=[{"SOUS_STRUC_1": "S1", "INTERFACE_1": "RIGHT", "SOUS_STRUC_2": "S2",
                  "INTERFACE_2": "LEFT"}], VERIF=[{}])
    gene = run("NUME_DDL_GENE", ctx, MODELE_GENE=model, METHODE="CLASSIQUE")
    k = run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=gene, OPTION="RIGI_GENE_C")
    assert k.type_name == "matr_asse_gene_c"
    alpha = abs(1.0 + 1j * eta) * 2.0
    assert k.conditioning == pytest.approx(alpha)
    assert k.values[0, 0] == pytest.approx(2.0 * (1.0 + 1j * eta))
    assert k.values[1, 2] == pytest.approx(alpha) and k.values[2, 2] == pytest.approx(-alpha)
    code, _, hint = error_of(lambda: run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=gene,
                                         OPTION="RIGI_GENE"))
    assert code == "E-GENE-COMPLEX" and "RIGI_GENE_C" in hint


def test_ritz_copies_a_source_on_another_numbering_dof_by_dof():
    from ressort.base.concepts import DofNumbering

    ctx = context()
    _, stiffness, mass, _, _ = _substructure(ctx, blocked=("N1",))
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1}])
    own = modes.numbering
    reversed_order = DofNumbering(model=own.model, dofs=own.dofs[::-1],
                                  blocked=own.blocked[::-1].copy(),
                                  imposed_values=own.imposed_values[::-1].copy())
    ritz = run("DEFI_BASE_MODALE", ctx, NUME_REF=reversed_order,
               RITZ=[{"MODE_MECA": (modes,)}, {"MODE_INTF": modes, "NMAX_MODE": 0}])
    assert ritz.numbering is reversed_order and ritz.n_modes == 1
    np.testing.assert_allclose(ritz.shapes[::-1, 0], modes.shapes[:, 0])
