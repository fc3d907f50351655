"""What people look at: plots of runs and comparisons, HTML reports, animations, and the folders
they are written into (:mod:`robustarm.output.folders`)."""
