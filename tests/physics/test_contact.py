"""Hertz contact, Eq. 17-19: exact elliptic integrals against closed forms."""

import math

import pytest
from scipy import special

from bearing_sim_ros.physics import contact

E_EFF = contact.effective_modulus(208e9, 0.3)


@pytest.mark.parametrize("ratio,tol", [(1.5, 0.05), (3.0, 0.03), (10.0, 0.03), (35.0, 0.03),
                                       (100.0, 0.07)])
def test_hamrock_brewe_close_to_exact(ratio, tol):
    # Hamrock & Brewe's closed forms are a few percent off, worst at the ends of
    # 1 < ry/rx <= 100; the paper bearing's raceway contacts are at ry/rx ~ 35
    c = contact.Curvature(1e-3, ratio * 1e-3)
    ex, hb = contact.ellipse_exact(c), contact.ellipse_hamrock_brewe(c)
    assert hb.kappa == pytest.approx(ex.kappa, rel=tol)
    assert hb.first_kind == pytest.approx(ex.first_kind, rel=tol)
    assert hb.second_kind == pytest.approx(ex.second_kind, rel=tol)
    kn_ex = contact.load_deflection_constant(c, E_EFF, ex)
    kn_hb = contact.load_deflection_constant(c, E_EFF, hb)
    assert kn_hb == pytest.approx(kn_ex, rel=tol)


def test_exact_ellipse_satisfies_hertz_relation():
    # ry/rx = (E(m)/(1-m) - K(m)) / (K(m) - E(m)), m = 1 - 1/kappa^2, with scipy's integrals
    c = contact.inner_race_curvature(32.94e-3, 8.7e-3, 0.52)
    el = contact.ellipse_exact(c)
    m = 1 - 1 / el.kappa ** 2
    k, e = special.ellipk(m), special.ellipe(m)
    assert (e / (1 - m) - k) / (k - e) == pytest.approx(c.ry / c.rx, rel=1e-9)
    assert el.first_kind == pytest.approx(k, rel=1e-9)
    assert el.second_kind == pytest.approx(e, rel=1e-12)


def test_circular_limit_is_classical_hertz():
    # kappa = 1: Eq. 18 reduces to F = 4/3 E* sqrt(R') d^1.5 with E* = E'/2 and the
    # classical radius R' = rx (Eq. 18's R is Hamrock's curvature-sum radius, rx/2 here)
    c = contact.Curvature(2e-3, 2e-3)
    assert contact.load_deflection_constant(c, E_EFF) == pytest.approx(
        2 / 3 * E_EFF * math.sqrt(c.rx), rel=1e-12)


def test_paper_bearing_constants():
    # reading notes: Hamrock-Brewe gives ~2.8e10 (inner), ~2.9e10 (outer), ~1.0e10 in series
    ci = contact.inner_race_curvature(32.94e-3, 8.7e-3, 0.52)
    co = contact.outer_race_curvature(32.94e-3, 8.7e-3, 0.52)
    ki = contact.load_deflection_constant(ci, E_EFF)
    ko = contact.load_deflection_constant(co, E_EFF)
    assert 2.4e10 < ki < 3.0e10 and 2.6e10 < ko < 3.2e10
    assert contact.series_constant(ki, ko) == pytest.approx(1.0e10, rel=0.1)


def test_series_constant_adds_deflections():
    k1, k2, f = 3e10, 2e10, 250.0
    d = (f / k1) ** (2 / 3) + (f / k2) ** (2 / 3)
    assert contact.series_constant(k1, k2) * d ** 1.5 == pytest.approx(f, rel=1e-12)


def test_edge_contact_is_extremely_elongated():
    c = contact.edge_curvature(8.7e-3, 1e-5, 0.52)
    el = contact.ellipse_exact(c)
    assert c.ry / c.rx > 1e4 and el.kappa > 100


def test_contact_stiffness_is_tangent_of_eq17():
    kn, f = 1e10, 300.0
    d = (f / kn) ** (2 / 3)
    h = 1e-12
    slope = kn * ((d + h) ** 1.5 - (d - h) ** 1.5) / (2 * h)
    assert contact.contact_stiffness(kn, f) == pytest.approx(slope, rel=1e-6)
