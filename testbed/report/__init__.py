"""What a batch run reports with: intervals for its rates and means, and its figures as PNG.

Used by `testbed sweep` and `testbed evaluate`; imports nothing of the project but errors,
and draws with OpenCV (no plotting library to install).
"""
