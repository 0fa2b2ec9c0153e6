"""The paper's analyses regenerated from our model, beside the paper's numbers.

``strip-analyze`` (:mod:`strip_model.paper.cli`) runs each part of Jung et al. (2013):
modes (Table 2, Fig. 5), compliance (Figs. 6, 8), DC gain and K_crit (eq. 62, Fig. 12,
Table 3), root locus (Fig. 13), stability threshold against K_int (Fig. 11), vibration
against K_PPF (Fig. 14) and the discrete controllers (eqs. 64-66).  Every analysis is a
function returning a JSON-ready dict; :mod:`.figures` draws it and :mod:`.report` writes
the Markdown report.  No ROS here.
"""
