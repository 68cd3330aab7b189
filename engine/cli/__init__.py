"""The ``ressort`` command line: its actions (run, check, bless, upgrade, plot, suites).

And the reports they print. The top floor: nothing else imports it."""
