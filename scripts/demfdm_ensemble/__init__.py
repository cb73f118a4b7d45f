"""The results of a packing ensemble (`scripts/demfdm ensemble`): the curves of K packings of the same cell on a
common settlement axis, their mean and the 95 % confidence band of the mean, and the stopping rule that chooses
K. Run by scripts/ensemble_results DIR (Debian's python3: numpy, h5py).

Modules, one concept each:
  student_t          the two-sided quantile of Student's t (A&S 26.7.3-4), standard library only
  ensemble_band      the mean of K curves and its Student-t confidence band
  stopping_rule      whether K packings are enough: the band's half width on n against the target
  packing_curves     the packings' results.h5 (and the untreated reference's) on a common settlement axis
  ensemble_outputs   DIR/summary.json and DIR/results.h5 (/ensemble) of the ensemble
  cli                the command line, exit codes
"""
