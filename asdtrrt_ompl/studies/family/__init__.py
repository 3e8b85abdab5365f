"""The roadway family benchmark (``problems/roadway-family.yaml``).

``report``    the family's report from its database and index: ratios, aggregates, targets;
``losses``    where AS-DTRRT loses on a family's transport;
``plots``     ``family_ratios.png`` and ``family_tightness.png``;
``followup``  the report as a follow-up of the family campaign, or again from a campaign
              directory (``benchmark/family_report.py``);
``task``      the whole task in every scene, a follow-up, or again from a campaign directory
              (``benchmark/family_task.py``).
"""
