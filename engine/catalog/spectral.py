"""REST_SPEC_TEMP: a harmonic result back to time by inverse discrete Fourier transform.

Facts from the 2013 catalog rest_spec_temp: RESU_GENE (harm_gene, tran_gene) or RESULTAT
(dyna_harmo, dyna_trans), one of them; METHODE 'PROL_ZERO' (default) or 'TRONCATURE';
SYMETRIE 'OUI' (default) or 'NON'; TOUT_CHAM or NOM_CHAM (up to 3 of DEPL, VITE, ACCE);
a harm_gene gives a tran_gene, a dyna_harmo a dyna_trans (and the reverse way, which
Ressort does not do). The transform itself is Ressort's (ressort.commands.spectral).
"""

from __future__ import annotations

from ressort.catalog.schema import EXCLUS, TEXT, UN_PARMI, ByCondition, Command, Simple, TypeIs

_TIME_TO_FREQUENCY = "the Fourier transform of a transient (time to frequency) is not " \
                     "supported"

REST_SPEC_TEMP = Command(
    "REST_SPEC_TEMP",
    Simple("RESU_GENE", ("harm_gene", "tran_gene"), doc="a generalized harmonic result"),
    Simple("RESULTAT", ("dyna_harmo", "dyna_trans"), doc="a physical harmonic result"),
    Simple("METHODE", TEXT, default="PROL_ZERO", into=("PROL_ZERO", "TRONCATURE"),
           doc="PROL_ZERO: the spectrum completed by zeros to a power of two"),
    Simple("SYMETRIE", TEXT, default="OUI", into=("OUI", "NON"),
           doc="NON: a one-sided spectrum, completed by Hermitian symmetry"),
    Simple("TOUT_CHAM", TEXT, into=("OUI",)),
    Simple("NOM_CHAM", TEXT, max=3, into=("DEPL", "VITE", "ACCE")),
    result=ByCondition(((TypeIs("RESU_GENE", ("harm_gene",)), "tran_gene"),
                        (TypeIs("RESU_GENE", ("tran_gene",)), "harm_gene"),
                        (TypeIs("RESULTAT", ("dyna_harmo",)), "dyna_trans"),
                        (TypeIs("RESULTAT", ("dyna_trans",)), "dyna_harmo"))),
    rules=(UN_PARMI("RESU_GENE", "RESULTAT"), EXCLUS("TOUT_CHAM", "NOM_CHAM")),
    doc="A harmonic result restored in time by inverse Fourier transform.")

COMMANDS = (REST_SPEC_TEMP,)
