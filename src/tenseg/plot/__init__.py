"""Figures of structures and results (matplotlib, imported only when drawing)."""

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
from .structure import draw as draw
from .structure import draw_displacement as draw_displacement
from .structure import save_figure as save_figure
