"""Element matrices: the numerical layer below the model and assembly commands.

Pure functions of geometry, section and material (numpy only), written from the
behaviour facts of ``shared/spec/elements.md``: local frames (``frames``), section
properties (``sections``), Euler and Timoshenko beams (``beam``) and bars (``bar``).
Nothing here knows about decks, diagnostics or concepts: a bad value raises
``ElementError`` and the command layer turns it into a located diagnostic.
"""


class ElementError(ValueError):
    """A value an element cannot be built from (zero length, negative section, ...)."""
