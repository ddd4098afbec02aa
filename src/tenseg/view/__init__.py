"""Interactive HTML views and the HTML analysis report (plotly, imported only when used).

- :func:`structure_figure`, :func:`view_html`, :func:`write_view`
  (:mod:`tenseg.view.interactive`): the structure in 3-D with member forces on
  hover, animated modes and animated simulations, as one self-contained HTML file;
- :func:`report_html`, :func:`write_report` (:mod:`tenseg.view.page`): the page
  of ``tenseg analyze TARGET --report out.html``;
- ``tenseg view`` is :data:`tenseg.cli.view.view_command`.
"""

from .interactive import figure_html as figure_html
from .interactive import structure_figure as structure_figure
from .interactive import view_html as view_html
from .interactive import write_view as write_view
from .modes import modal_inputs as modal_inputs
from .page import report_html as report_html
from .page import write_report as write_report

__all__ = ["figure_html", "modal_inputs", "report_html", "structure_figure", "view_html",
           "write_report", "write_view"]
