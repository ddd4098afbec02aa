"""Figures of structures and results (matplotlib, imported only when drawing).

:func:`draw` draws a structure (coloured by force on request, supports and
loads marked), :func:`draw_mode` and :func:`draw_displacement` a displaced one
with the scale stated, :func:`plot_result` any result (``result.plot()``);
:mod:`tenseg.plot.notebook` gives the notebook views.
"""

from .figures import MU_LABEL as MU_LABEL
from .figures import ORDER_LABEL as ORDER_LABEL
from .figures import MarkedPoints as MarkedPoints
from .figures import drawn_figure as drawn_figure
from .figures import evaluate_curves as evaluate_curves
from .figures import example_figure as example_figure
from .figures import labelled_lines as labelled_lines
from .figures import marked_lines as marked_lines
from .figures import plot_curves_over as plot_curves_over
from .figures import plot_mass_ratio_curves as plot_mass_ratio_curves
from .figures import render_figure as render_figure
from .figures import use_headless_backend as use_headless_backend
from .modes import draw_mode as draw_mode
from .modes import draw_modes as draw_modes
from .modes import mode_displacement as mode_displacement
from .results import has_plot as has_plot
from .results import plot_class1_partition as plot_class1_partition
from .results import plot_class1_residuals as plot_class1_residuals
from .results import plot_condensation as plot_condensation
from .results import plot_displacements as plot_displacements
from .results import plot_modes as plot_modes
from .results import plot_prestress as plot_prestress
from .results import plot_report as plot_report
from .results import plot_result as plot_result
from .results import plot_self_stress as plot_self_stress
from .results import plot_stability as plot_stability
from .results import plot_vibration as plot_vibration
from .results import plot_volume as plot_volume
from .results import result_projection as result_projection
from .structure import color_values as color_values
from .structure import draw as draw
from .structure import draw_displacement as draw_displacement
from .structure import figure_size as figure_size
from .structure import save_figure as save_figure
