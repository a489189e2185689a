"""fda's demo scripts ported to Python (crosscheck/demos/), run live beside R's own demo.

R's demo lines are run here with the computations only (no plots) and with the two substitutions the
port's docstring explains (fda 6.3.0 has no ``fRegressStderr`` and no ``weatherdata``). CanadianWeather
comes from R at test time. ``inprod="r"``: agreement within 1e-10 relative.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]
DEMOS = Path(__file__).resolve().parents[1] / "crosscheck" / "demos"

R_WEATHER_ANOVA = """function() {
zmat <- matrix(0,35,5)
zmat[,1] <- 1; zmat[1:15,2] <- 1; zmat[25:31,3] <- 1; zmat[16:24,4] <- 1; zmat[32:35,5] <- 1
z36 <- matrix(1,1,5); z36[1] <- 0
zmat <- rbind(zmat, z36)
daytime <- (0:364) + 0.5
dayrange <- c(0,365)
harmaccelLfd <- vec2Lfd(c(0,(2*pi/365)^2,0), dayrange)
anova <- function(dayfd, y2cMap) {
  p <- 5
  xfdlist <- vector("list",p)
  for (j in 1:p) xfdlist[[j]] <- zmat[,j]
  betabasis <- create.fourier.basis(dayrange, 13)
  betafdPar <- fdPar(fd(matrix(0,13,1), betabasis), harmaccelLfd, 0, TRUE)
  betalist <- vector("list",p)
  for (j in 1:p) betalist[[j]] <- betafdPar
  fRegressList <- fRegress(dayfd, xfdlist, betalist)
  yhatmat <- eval.fd(daytime, fRegressList$yhatfdobj)
  ymat <- eval.fd(daytime, dayfd)
  resmat <- ymat[,1:35] - yhatmat[,1:35]
  SigmaE <- var(t(resmat))
  stderrList <- fRegress.stderr(fRegressList, y2cMap, SigmaE)   # the demo's fRegressStderr
  list(beta=sapply(fRegressList$betaestlist, function(b) b$fd$coefs), SigmaE=SigmaE,
       se=sapply(stderrList$betastderrlist, function(b) b$coefs), resmat=resmat)
}
daybasis15 <- create.fourier.basis(dayrange, 15)
smoothList <- smooth.basis(daytime, CanadianWeather$dailyAv[,,"Temperature.C"], daybasis15)
daytempfd <- smoothList$fd
daytempfd$coefs <- cbind(daytempfd$coefs, matrix(0,15,1))
temp <- anova(daytempfd, smoothList$y2cMap)
tempresfdobj <- smooth.basis(daytime, temp$resmat, fdPar(daybasis15, harmaccelLfd, 1e5))$fd
daybasis21 <- create.fourier.basis(dayrange, 21)
smoothList <- smooth.basis(daytime, CanadianWeather$dailyAv[,,"Precipitation.mm"], daybasis21)  # weatherdata$precav
dayprecfd <- smoothList$fd
dayprecfd$coefs <- cbind(dayprecfd$coefs, matrix(0,21,1))
prec <- anova(dayprecfd, smoothList$y2cMap)
precresfdobj <- smooth.basis(daytime, prec$resmat, fdPar(daybasis21, harmaccelLfd, 1e5))$fd
list(temp=temp[1:3], prec=prec[1:3], tempres=tempresfdobj$coefs, precres=precresfdobj$coefs)
}"""


def _load(name: str):  # noqa: ANN202 - a module
    spec = importlib.util.spec_from_file_location(name, DEMOS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def rel(a: object, b: object) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_weather_anova_demo_matches_r() -> None:
    from crosscheck.rbridge import get_session

    demo = _load("weatherANOVA")
    out = demo.run(demo.load_data(), inprod="r")
    r = get_session()(R_WEATHER_ANOVA)
    for part in ("temp", "prec"):
        ours, theirs = out[part], r[part]
        beta = np.column_stack([b.coefficients[0] for b in ours["fit"].betaestlist])
        assert rel(beta, theirs["beta"]) < 1e-10, part
        assert rel(ours["SigmaE"], theirs["SigmaE"]) < 1e-10, part
        se = np.column_stack([b.coefficients[0] for b in ours["stderr"].betastderrlist])
        assert rel(se, theirs["se"]) < 1e-10, part
    assert rel(out["weatherANOVA"]["tempresfd"].coefficients.T, r["tempres"]) < 1e-10
    assert rel(out["weatherANOVA"]["precpresfd"].coefficients.T, r["precres"]) < 1e-10
    assert len(out["figures"]) == 12
