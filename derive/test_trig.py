import sympy as sp

from tririse.derive.trig import is_identically_zero, trig_reduce

a, b, x = sp.symbols("a b x", real=True)


def test_pythagorean_identity_is_zero():
    assert is_identically_zero(sp.sin(a) ** 2 + sp.cos(a) ** 2 - 1, [a])


def test_tan_and_sec_reduce_through_sin_and_cos():
    assert is_identically_zero(sp.tan(a) * sp.cos(a) - sp.sin(a), [a])
    assert is_identically_zero(sp.sec(a) ** 2 - sp.tan(a) ** 2 - 1, [a])


def test_non_identity_is_not_zero():
    assert not is_identically_zero(sp.sin(a) - sp.cos(a), [a])
    assert not is_identically_zero(sp.sin(a) * sp.cos(b) - sp.sin(b) * sp.cos(a), [a, b])
    assert not is_identically_zero(x * sp.sin(a) ** 2 - x, [a])


def test_double_angle_expands():
    assert is_identically_zero(sp.sin(2 * a) - 2 * sp.sin(a) * sp.cos(a), [a])


def test_trig_reduce_keeps_value():
    e = x * (sp.sin(a) ** 2 + sp.cos(a) ** 2) * sp.cos(b) + sp.sin(a) ** 3
    r = trig_reduce(e, [a, b])
    assert is_identically_zero(r - e, [a, b])
    assert sp.count_ops(r) < sp.count_ops(e)
