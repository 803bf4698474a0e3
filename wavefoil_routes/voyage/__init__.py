"""Voyages: routes, marching two ships along them, and statistics of the fuel savings.

* :mod:`.route` -- geodesic routes and positions along them;
* :mod:`.simulate` -- the voyage rules (power balance, retraction, abort and redraw);
* :mod:`.statistics` -- histograms, summaries, bootstrap and convergence per study cell.
"""
