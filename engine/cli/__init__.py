"""The ``ressort`` command line: one module per action, their options, the reports.

The top layer: nothing of the engine imports it (``main`` parses and dispatches,
``options`` holds every action's options, ``cases`` reads a case for any action)."""
