"""Looking at motions: matplotlib plots (``plot``) and Rerun recordings (``rerun``)."""
