"""The subcommands of ``railhunt``, one module per group; each lists them in ``COMMANDS`` (see :mod:`.command`)."""
