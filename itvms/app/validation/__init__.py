"""``itvms validate``: every check of the model against an outside source, as a report.

Modules: :mod:`~itvms.app.validation.references` (the published formulas and closed forms, one place
each), :mod:`~itvms.app.validation.check` (the :class:`Check` row), one module of checks per layer
(``stiffness_checks``, ``contact_checks``, ``dynamics_checks``, ``trend_checks``) and
:mod:`~itvms.app.validation.report` (markdown, JSON, figures). The runner is :mod:`itvms.app.cmd_validate`.
"""

from itvms.app.validation.check import Check, Group

__all__ = ["Check", "Group"]
