"""A MuJoCo world for the slave: the slave arm and its surroundings from an MJCF scene.

A scenario's ``[slave.world]`` table (:class:`~bilateral.world.spec.WorldSpec`) names a scene;
the run then steps the slave in MuJoCo (:mod:`bilateral.world.driver`), measures the
environment force with the scene's force/torque sensor at the tool, and keeps the master, the
controllers and the channel compiled (:mod:`bilateral.world.tick`). ``docs/world.md``.

This package's ``__init__`` imports nothing heavy: the scenario's arm table imports
:mod:`bilateral.world.spec` and :mod:`bilateral.world.scene` while the loop is not loaded.
"""
