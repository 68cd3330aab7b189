"""What surrounds a run on the operating system.

Signals and time limits, a closed pipe, the results lock, output paths, bounded inputs."""
