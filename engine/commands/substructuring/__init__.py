"""Dynamic sub-structuring (substructuring.md): the commands of the catalog family
``substructuring`` and the pieces other families call (MODE_ITER_SIMULT on a generalized
model, projection on its modes, the transient on its numbering).

Modules: ``interfaces`` (DEFI_INTERF_DYNA, DEFI_BASE_MODALE, MACR_ELEM_DYNA),
``generalized_model`` (DEFI_MODELE_GENE, NUME_DDL_GENE, ASSE_MATR_GENE, ASSE_VECT_GENE),
``gene_modes`` (modes and projection), ``gene_transient`` (the augmented system of §10),
``restore`` (DEFI_SQUELETTE, REST_SOUS_STRUC), ``ritz`` (DEFI_BASE_MODALE RITZ),
``macros`` (CREA_ELEM_SSD, ASSE_ELEM_SSD), ``random_matrices`` (GENE_MATR_ALEA).
"""

from ressort.commands.substructuring import (  # noqa: F401  (register the commands)
    generalized_model,
    interfaces,
    macros,
    random_matrices,
    restore,
)
