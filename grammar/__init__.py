"""The command-language grammar (``aster.lark``), shipped inside the package as ``ressort.grammar``."""
