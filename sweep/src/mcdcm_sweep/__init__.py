"""mcdcm-sweep: push-recovery maps and Monte-Carlo sweeps over model errors of the multi-contact
DCM controller (Mesesan et al., ICRA 2017) as ``MultiContactDcm.fmu`` (TORO) or a URDF robot's
``RobotDcm`` FMU, with its internal plant, each case one FMU simulation on a Dask worker.

Modules, one concept each: ``sweepfile`` (YAML → a validated Sweep, errors with file, line and
field), ``cases`` (the grid × seeded draws → Case with a stable case_id), ``fmu_case`` (one case
on a cached FMU2Slave), ``runner`` (Dask: LocalCluster or a scheduler; serial in-process),
``table`` (Parquet), ``recovery`` (largest recovered push per direction and onset), ``plot``
(the push-recovery map and the Monte-Carlo histograms), ``bench`` (1 vs 2 workers), ``cli``.
"""

__version__ = "0.1.0"
