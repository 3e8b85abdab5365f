"""AS-DTRRT's parameters, declared once (the paper's symbols in their docs).

The table is :class:`~asdtrrt_ompl.planners.asdtrrt.ASDTRRT`'s ``PARAMS``: its constructor
keywords, the attributes of the same names, the planner files' checks and the benchmark's
recorded settings all come from it (:mod:`~asdtrrt_ompl.planners.params`).  The cuts'
switch was once called ``simplify`` (a name that now means only OMPL's PathSimplifier) and
their rounds ``shortcut_rounds``: the old keywords are refused with a hint naming the new.
"""

from __future__ import annotations

from asdtrrt_ompl.planners.params import anything, choice, declare, integer, numeric, switch

#: Choices of ``rho_form``: eq (12) as printed, or as the paper's prose describes it.
RHO_FORMS = ("printed", "prose")

#: Choices of ``attract_to``: the target of eq (7)'s attraction for a tree's extension.
ATTRACT_TO = ("nearest", "root")

#: S0 when ``step_size`` is 0: this fraction of the space's maximum extent, so that the
#: largest adaptive step (2 S0) is RRTConnect's default range (0.2 of the extent).  (The
#: paper's 10 mm on a ~100 mm map is about 0.07 of the map's diagonal; 0.05 made twice the
#: iterations and 1.3-1.6x the time on the generic benchmark's box worlds, measured.)
DEFAULT_S0_FRACTION = 0.1


#: AS-DTRRT's parameters.
PARAMS = declare(
    switch("apf", True, "Artificial potential field guidance, eq (9) (False: F = F_rand)."),
    switch("adaptive_step", True, "Adaptive step of eqs (10)-(12) (False: the fixed step S0)."),
    switch("shrink_retry", True, "Shrink a blocked extension step and retry it (§3.1.2; "
           "False: a blocked step is dropped)."),
    numeric("step_size", 0.0, "S0 of eq (10), state units; 0 = 0.1 x the space's maximum "
            "extent (DEFAULT_S0_FRACTION: the largest step 2 S0 is RRTConnect's range)."),
    numeric("alpha", 0.0, "Distance sensitivity of eq (12), 1/(state unit); 0 = ln(10) / the "
            "start-goal distance (rho spans 0.1-0.9 over the query); the paper's literal 0.8 "
            "is per mm."),
    choice("rho_form", "printed", RHO_FORMS, "eq (12) as printed, rho = 1 - exp(-alpha d) "
           "(the step grows away from the target), or as the paper's prose describes it, "
           "rho = exp(-alpha d) (the step grows near the target)."),
    numeric("phi_att", 0.5, "Magnitude of F_att relative to the unit F_rand (eq (7)'s "
            "coefficient; not given in the paper: 0.5 makes the target direction a bias, "
            "not a rule)."),
    numeric("phi_rep", 0.25, "Dimensionless repulsive coefficient of eq (8) (see "
            "environment.repulsive_magnitude): |F_rep| is 4 phi_rep at d0/2; capped by "
            "rep_limit."),
    numeric("d0", 0.0, "Distance threshold of eq (8), state units; 0 = S0/2 (repulsion acts "
            "only in the last half step before an obstacle; d0 = S0 pushed the trees out of "
            "the 10-20 mm gaps of problems/plane2d.yaml, measured)."),
    numeric("d_obs", 10.0, "D_obs of eq (11), obstacle points (not given in the paper).",
            low_open=True),
    numeric("radius", 0.0, "Neighbourhood radius in which N_obs (eq (11)) is counted, state "
            "units; 0 = 2 S0 (the largest step)."),
    numeric("shrink", 0.5, "Factor applied to a blocked step before retrying (§3.1.2).",
            low_open=True, high=1.0, high_open=True),
    numeric("shrink_floor", 0.5, "Smallest retried step as a fraction of S0 (a blocked step "
            "of S0 to 2 S0 is retried once or twice; 0.2 added many short nodes against "
            "walls, measured).", low_open=True, high=1.0),
    numeric("goal_bias", 0.05, "Probability that x_rand is one of the other tree's roots.",
            high=1.0),
    switch("cut_corners", True, "Cut the first solution's corners (planners.cuts; False: "
           "return the raw path)."),
    anything("environment", "Source of F_rep and N_obs (an environment.Environment); "
             "None: the validity checker's clearance() where it is meaningful and "
             "auto_environment is on (ClearanceEnvironment), else NoEnvironment (F_rep = 0, "
             "N_obs = 0)."),
    switch("auto_environment", True, "With no environment given, probe the validity "
           "checker's clearance() (at states derived from the space's bounds, not the seed) "
           "and guide by it where it is meaningful (finite, positive somewhere, not constant; "
           "OMPL's default returns 0); False: no probe and no guidance calls (NoEnvironment)."),
    numeric("clearance_share", 0.2, "Most share of the solve's work that guidance by "
            "clearance() may take (eq (8) and eq (11)), counted in calls: a clearance() call "
            "weighs its cost against isValid (timed by the probe, rounded to a power of 2; "
            "below 8 it is never rationed), an isValid call 1.  Past the share, nodes are not "
            "asked (they grow unguided) until it is free again; 1: never rationed.",
            low_open=True, high=1.0),
    numeric("clearance_lipschitz", 0.0, "A bound L with |clearance(x) - clearance(y)| <= "
            "L |x - y| in the state space's metric (1: a point robot whose clearance is the "
            "distance in the state's units); with it and OMPL's discrete motion validator, "
            "motions are certified by free balls of radius clearance / L.  0: no bound known "
            "(a workspace distance on an arm): clearance() guides only, it never certifies.",
            allow_inf=False),
    switch("clearance_checks", True, "Use the clearance certificate where "
           "clearance_lipschitz is stated and the probe does not refute it (False: the "
           "validator's samples, and a 4x denser check of the returned motions)."),
    integer("max_iterations", 0, "Stop with TIMEOUT after this many extensions (0: "
            "unlimited); the paper's protocol uses 5000."),
    choice("attract_to", "nearest", ATTRACT_TO, "Target of the attraction (eq (7)) and of rho "
           "(eq (12)): the other tree's node nearest x_near (§3.1.1's rapid connection of the "
           "dual trees) or the other tree's nearest root (the goal for the start tree)."),
    numeric("rep_limit", 1.0, "Cap on |F_rep| as a multiple of |F_rand + F_att| (inf: eq (8) "
            "uncapped, which doubled nodes and motion checks on problems/plane2d.yaml).",
            allow_inf=True),
    integer("cut_rounds", 3, "Rounds of corner cuts after the jumps (planners.cuts; each "
            "costs about one more check of the path's length)."),
    switch("lazy", True, "Lazy motion checks (planners.motion_checks): the search and the "
           "cuts ask the cheap check (the arm's sampled configurations; the validator's own "
           "samples), only the returned path's motions get the full check (the swept "
           "certificate; 4x denser samples), and nothing is checked twice; failures are "
           "remembered and repaired.  False: every motion gets the full check."),
    renamed={"simplify": "cut_corners", "shortcut_rounds": "cut_rounds"},
)
