"""Runnable examples: ``python -m dhlab.examples.<name>``.

* :mod:`dhlab.examples.seed_experiment` - the seed's experiment, reproduced: FK checked in
  PyBullet, joint and Cartesian trajectories tracked under position control.
"""
