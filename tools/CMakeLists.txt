# The cooperrisk command-line front end.
