"""Running a command line in-process, for the bad-input and CLI tests."""


def run(main, argv, capsys):
    """(exit code, stdout, stderr) of a command line run in-process."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err
