# Nothing but comments is an empty file too.

# task: fixture_ladder
