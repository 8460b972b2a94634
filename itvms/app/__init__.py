"""The face: command-line jobs and study/sweep runners that tie the core, dynamics and logs together."""
