"""Command-line interface: thin, it only parses arguments and calls the library."""
