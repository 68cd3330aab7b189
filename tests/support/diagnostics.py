"""What a failing call reports, for tests that check the words a user reads.

Shared by the command tests that assert on the first diagnostic of a ``DeckError``
(its code, message and hint) rather than on the exception itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from ressort.base.diagnostics import DeckError


def error_of(call: Callable[[], Any]) -> tuple[str, str, str | None]:
    """(code, message, hint) of the first diagnostic ``call()`` raises; fails if it does not."""
    with pytest.raises(DeckError) as caught:
        call()
    diagnostic = caught.value.diagnostics[0]
    return diagnostic.code, diagnostic.message, diagnostic.hint
