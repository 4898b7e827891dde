"""pywear.wear: the seed-000 regression as a bare formula."""
import pytest

import pywear


def test_choteborsky_rate_at_a_g65_point():
    # 100 N on 2.64 cm^2, abrasive 1100 HV30, steel 500 HV30, worked by hand:
    # 9e-5*37.8788 + 1.03e-3*2.2 + 7e-5*37.8788*2.2 = 3.4091e-3 + 2.266e-3 + 5.8333e-3
    # = 0.0115084 mm^3/m, the figure the archard plugin's test reproduces (1e-6 relative: the
    # hand value is rounded to 6 digits)
    assert pywear.wear.choteborsky_rate(100.0, 2.64, 1100.0, 500.0) == pytest.approx(
        0.0115084, rel=1e-5)


def test_choteborsky_rate_is_linear_in_load_at_fixed_hardness():
    # dW/dF = (9e-5 + 7e-5 Ha/Hm)/S exactly: a finite difference is exact for a linear law
    w1 = pywear.wear.choteborsky_rate(20.0, 2.64, 900.0, 400.0)
    w2 = pywear.wear.choteborsky_rate(80.0, 2.64, 900.0, 400.0)
    assert (w2 - w1) / 60.0 == pytest.approx((9e-5 + 7e-5 * 900 / 400) / 2.64, rel=1e-12)


def test_choteborsky_rate_refuses_outside_the_fitted_domain():
    with pytest.raises(ValueError, match=r"Hm = 150.0 HV30 is outside the fitted domain \[200, 800\]"):
        pywear.wear.choteborsky_rate(50.0, 2.64, 900.0, 150.0)
    assert pywear.wear.choteborsky_rate(50.0, 2.64, 900.0, 150.0, strict=False) > 0
    with pytest.raises(ValueError, match="S = 0"):
        pywear.wear.choteborsky_rate(50.0, 0, 900.0, 400.0)
