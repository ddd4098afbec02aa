"""The fixed texts of the HTML analysis report (:mod:`tenseg.view.page`).

Its style sheet (:data:`CSS`: on screen the interactive view, on paper its
still picture), the plain explanations of each verdict (:data:`VERDICTS`),
load case (:data:`LOAD_CASES`) and choice of force densities (:data:`USED`),
and the glossary (:data:`GLOSSARY`), written for a reader new to tensegrity.
"""

from __future__ import annotations

__all__ = ["CSS", "GLOSSARY", "LOAD_CASES", "USED", "VERDICTS"]

#: The page's style sheet, inline in its head.
CSS = """
body { font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
       color: #1d2330; margin: 0; background: #f5f6f8; }
main { max-width: 1000px; margin: 0 auto; padding: 24px 32px 48px; background: white; }
h1 { font-size: 26px; margin: 8px 0 4px; }
h2 { font-size: 19px; margin: 32px 0 8px; border-bottom: 2px solid #e3e6ec;
     padding-bottom: 4px; }
p.lead { color: #4a5366; margin-top: 0; }
p.contents a { color: #1f5fbf; text-decoration: none; }
.verdict { border-radius: 8px; padding: 12px 16px; margin: 16px 0; font-size: 16px; }
.verdict.good { background: #e7f5ea; border-left: 6px solid #1a8f3a; }
.verdict.bad { background: #fdecea; border-left: 6px solid #c0392b; }
.verdict.warn { background: #fff6e0; border-left: 6px solid #d68910; }
table { border-collapse: collapse; margin: 8px 0; font-size: 14px; }
th, td { padding: 4px 10px; border-bottom: 1px solid #e3e6ec; text-align: left;
         vertical-align: top; }
th { background: #f0f2f6; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.explain { color: #4a5366; }
.figures { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
figure { margin: 0; }
figure img { max-width: 460px; border: 1px solid #e3e6ec; border-radius: 4px; }
figcaption { font-size: 13px; color: #4a5366; max-width: 460px; }
.bar { color: #8b1a1a; font-weight: 600; }
.string { color: #1f5fbf; font-weight: 600; }
.bad { color: #c0392b; }
ul.notes li { margin-bottom: 4px; }
dl.glossary dt { font-weight: 600; margin-top: 8px; }
dl.glossary dd { margin-left: 16px; color: #33394a; }
pre { background: #f5f6f8; padding: 8px; overflow-x: auto; font-size: 13px; }
.scroll { max-height: 520px; overflow-y: auto; border: 1px solid #e3e6ec; }
.interactive { border: 1px solid #e3e6ec; border-radius: 4px; margin: 8px 0; }
p.caption { font-size: 13px; color: #4a5366; margin: 4px 0 8px; }
p.note { background: #fff6e0; border-left: 6px solid #d68910; padding: 6px 12px; }
/* on screen the interactive view, on paper its still picture (WebGL does not print) */
@media screen { .interactive ~ .figures.still { display: none; } }
@media print { .interactive { display: none; } }
"""

#: Per stiffness verdict: the box's kind (good, warn, bad), the verdict in short, explained.
VERDICTS = {
    "stable": ("good", "Stable.", "Every small displacement that is not a rigid motion of the "
               "whole structure stores energy: all elastic eigenvalues of the stiffness matrix "
               "are positive, so after a small push the structure springs back."),
    "infinitesimal mechanism": ("warn", "Not stiff in every direction (an infinitesimal "
                                "mechanism).", "At least one elastic eigenvalue of the stiffness "
                                "matrix is zero: the structure can move a little without "
                                "stretching or compressing any member, so it gives way under "
                                "some loads. More prestress, more strings or supports stiffen "
                                "it."),
    "unresolved": ("warn", "Not resolved.", "The smallest elastic eigenvalue is so close to "
                   "zero that the error of its computation covers the difference: the "
                   "computation cannot tell whether the structure is stable or gives way in "
                   "some direction, so it is not called stable. The verdict gives the numbers."),
    "unstable": ("bad", "Unstable.", "At least one elastic eigenvalue of the stiffness matrix "
                 "is negative: some small displacement releases energy, so the structure "
                 "would not stay in this shape. Compression in the bars is too high for "
                 "the string stiffness, or the members are arranged so that they cannot "
                 "hold the shape."),
}

#: The terms of the page, explained.
GLOSSARY = (
    ("Node", "A joint where members meet. Its position is a point in space."),
    ("Bar", "A stiff member that pushes (carries compression). Drawn thick and dark red."),
    ("String", "A cable that can only pull (carries tension); a string asked to push goes "
               "slack. Drawn thin and blue."),
    ("Class k", "The largest number of bars meeting at one node. Class 1: no two bars "
                "touch (bars 'float' in a net of strings)."),
    ("Force density σ", "Member force divided by member length (N/m); positive in tension. "
                        "A string needs σ ≥ 0, a bar normally σ ≤ 0."),
    ("Equilibrium matrix", "The matrix that turns member force densities into the forces "
                           "they exert on the nodes. Its rank counts the independent ways "
                           "members can push and pull the nodes."),
    ("Self-stress state", "A way the members can hold forces with no load applied: the "
                          "forces cancel at every node. A tensegrity needs at least one, "
                          "because this is its prestress."),
    ("Mechanism", "A motion of the nodes that, to first order, changes no member length. "
                  "Rigid motions (moving or turning the whole structure) are mechanisms; "
                  "the others are internal mechanisms, which prestress can stiffen."),
    ("Prestress", "Tension in the strings and compression in the bars that exists before "
                  "any load, locked in by the self-stress."),
    ("Margin", "How far the prestress is from violating a sign condition: the smallest "
               "force density of any member (strings pulling, bars pushing) when the largest "
               "is 1 N/m (larger is safer; 0 means some member carries nothing)."),
    ("Stiffness matrix K", "The matrix relating small node displacements to the restoring "
                           "forces; it combines the members' axial stiffness with the "
                           "prestress."),
    ("Elastic eigenvalue", "An eigenvalue of K on the displacements that are not rigid "
                           "motions (N/m). Each is the stiffness of the structure along one "
                           "displacement pattern (a mode); the lowest is the weakest way to "
                           "deform it."),
    ("Residual", "What is left unbalanced at the nodes by the member forces (N); zero up to "
                 "rounding at an equilibrium."),
)


#: How the displacements of each load case were obtained.
LOAD_CASES = {
    "carried": "The force densities already balance the loads: the drawing shows the loaded "
               "equilibrium. The displacements are the response to the same load applied "
               "once more (linearised).",
    "increment": "The loads come on top of the prestress: the displacements and member forces "
                 "are the linearised response to them.",
    "unbalanced": "The force densities balance neither the loads nor zero: this state is not "
                  "an equilibrium under these loads.",
}


#: Whose force densities were analysed, in words.
USED = {"given": "the structure's own force densities",
         "lp": "force densities computed by the prestress linear program",
         "none": "no prestress (the structure is analysed unstressed)"}
