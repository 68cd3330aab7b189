"""REST_SPEC_TEMP: a harmonic result (harm_gene, dyna_harmo) restored in time.

No spec describes the reference's transform (seismic_phys_harm.md leaves REST_SPEC_TEMP
out); Ressort's is the normalised inverse discrete Fourier transform of the stored spectrum
(1/N_t times the superposition of the harmonics; the scale sdld21b's printed differences
point to):

- the frequencies must be equally spaced, f_k = j_k·df with integer j_k ≥ 0 (a list that
  does not start at 0 is completed by zeros below its first frequency);
- METHODE='PROL_ZERO' completes the spectrum by zeros up to N = the next power of two
  above the last index; 'TRONCATURE' keeps N = last index + 1;
- SYMETRIE='NON' (a one-sided spectrum): the signal is real, x(t) = (X_0 + 2 Re Σ_{k≥1}
  X_k e^{2iπ f_k t}) / (2N) on 2N instants t_n = n/(2N df); SYMETRIE='OUI' (the spectrum
  taken as it is): x(t) = Re Σ_k X_k e^{2iπ f_k t} / N on N instants t_n = n/(N df).

The result is a tran_gene (from a harm_gene, on the same basis: the fields not asked for
are held as zeros) or a dyna_trans (from a dyna_harmo, with the fields asked for;
TOUT_CHAM: all the input holds).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    GeneralizedHarmonic,
    GeneralizedTransient,
    PhysicalHarmonic,
    PhysicalTransient,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_list

CMD = "REST_SPEC_TEMP"


def spectrum_grid(freqs: np.ndarray, ctx: RunContext) -> tuple[float, np.ndarray]:
    """(df, integer index of each frequency) of an equally spaced list."""
    if freqs.size < 2:
        ctx.error("E-FFT-GRID", "a time restitution needs two frequencies at least",
                  path=f"{CMD} / RESU_GENE")
    steps = np.diff(freqs)
    df = float(steps[0])
    if df <= 0 or np.any(np.abs(steps - df) > 1e-6 * df):
        ctx.error("E-FFT-GRID", "the frequencies of the harmonic result are not equally "
                  "spaced: an inverse FFT needs a uniform grid",
                  hint="compute the harmonic response on DEFI_LIST_REEL(DEBUT=..., "
                       "INTERVALLE=_F(JUSQU_A=..., PAS=...))", path=f"{CMD} / RESU_GENE")
    index = freqs / df
    rounded = np.rint(index)
    if np.any(np.abs(index - rounded) > 1e-6) or rounded[0] < 0:
        ctx.error("E-FFT-GRID", f"the first frequency {float(freqs[0]):.10g} is not a "
                  f"non-negative multiple of the step {df:.10g}", path=f"{CMD} / RESU_GENE",
                  hint="start the frequency list at 0 or at a multiple of its step")
    return df, rounded.astype(np.int64)


def to_time(values: np.ndarray, index: np.ndarray, df: float, method: str,
            symmetric: bool) -> tuple[np.ndarray, np.ndarray]:
    """(instants, signals) of spectra ``values`` (n_freq, n) placed at ``index``."""
    last = int(index[-1]) + 1
    size = last if method == "TRONCATURE" else 1 << max(last - 1, 1).bit_length()
    spectrum = np.zeros((size, values.shape[1]), dtype=np.complex128)
    spectrum[index] = values
    if symmetric:
        signal = np.real(np.fft.ifft(spectrum, axis=0))
        count = size
    else:
        count = 2 * size
        signal = np.fft.irfft(spectrum, n=count, axis=0)
    return np.arange(count) / (count * df), signal


@implements("REST_SPEC_TEMP")
def rest_spec_temp(args: dict[str, Any], ctx: RunContext) -> Any:
    source = args.get("RESU_GENE") or args.get("RESULTAT")
    if not isinstance(source, GeneralizedHarmonic | PhysicalHarmonic):
        ctx.error("E-NOT-SUPPORTED", "REST_SPEC_TEMP restores harmonic results in time; the "
                  "transform of a transient into frequencies is not supported",
                  path=f"{CMD} / {'RESU_GENE' if 'RESU_GENE' in args else 'RESULTAT'}")
    names = list(source.fields) if args.get("TOUT_CHAM") == "OUI" or "NOM_CHAM" not in args \
        else [str(n) for n in as_list(args["NOM_CHAM"])]
    for name in names:
        if name not in source.fields:
            ctx.error("E-FFT-FIELD", f"{source.name} holds no field {name}",
                      hint=f"it holds {', '.join(source.fields)}", path=f"{CMD} / NOM_CHAM")
    df, index = spectrum_grid(np.asarray(source.frequencies, dtype=np.float64), ctx)
    method = str(args.get("METHODE", "PROL_ZERO"))
    symmetric = str(args.get("SYMETRIE", "OUI")) == "OUI"
    fields, instants = {}, np.zeros(0)
    for name in names:
        instants, fields[name] = to_time(np.asarray(source.fields[name]), index, df, method,
                                         symmetric)
    if isinstance(source, PhysicalHarmonic):
        return PhysicalTransient(numbering=source.numbering, instants=instants,
                                 fields=fields, first_order=0)
    step = float(instants[1] - instants[0]) if instants.size > 1 else 0.0
    # a tran_gene holds its three fields: those not restored are zero (UNSURE: the
    # reference's are allocated, their content is not documented)
    size = int(np.asarray(source.basis.shapes).shape[1])
    columns = {"INST": instants, "ORDRE": np.arange(instants.size, dtype=np.int64),
               "PAS": np.full(instants.size, step),
               **{name: np.zeros((instants.size, size)) for name in ("DEPL", "VITE", "ACCE")},
               **fields}
    return GeneralizedTransient(basis=source.basis, chocs=[], scheme="FFT", step=step,
                                n_steps=max(instants.size - 1, 0), columns=columns)
