"""Physics: motion checks in PyBullet (``validate``)."""
