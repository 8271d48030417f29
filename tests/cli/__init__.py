"""Tests of the command line modules that have no package of their own to sit under."""
