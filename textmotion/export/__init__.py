"""Motions out to other tools: BVH (Blender, animation pipelines) and MuJoCo (MJCF and a qpos trajectory)."""
