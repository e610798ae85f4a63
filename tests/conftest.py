import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TEXTMOTION_CACHE", os.path.join(os.path.dirname(__file__), "..", "runs", ".test-cache"))
