# gvdtg params file: every key with its default. Absent keys keep the default.
explorer:
  robot_radius_m: 0.105  # robot disk radius [m]
  denoise: true  # run the incremental denoiser (Alg. 1)
  frontiers_on_raw: true  # frontier tests read the raw explored map, not the denoised one
  reached_m: 0.3  # a frontier this close to the robot counts as visited [m]
  grid_fallback: true  # use grid frontiers when no GVD cell is a frontier
  fallback_min_frontier_m: 0.3  # smallest grid frontier group of the fallback [m]
  uncovered_frontiers: true  # grid frontiers no GVD frontier covers are candidates too
  uncovered_min_frontier_m: 0.5  # smallest such grid frontier group [m]
denoise:
  window: 5  # vote window side [cells], odd
  vote_threshold: 3  # unknown -> free when the count is > this
  count: free  # one of free, known
gvd:
  dense_window_m: 5  # side of M_high around the robot [m]
  step_high_cells: 1  # fine step inside M_high [cells]
  step_low_cells: 8  # coarse step outside M_high [cells]
  r_min_m: 0.15  # minimum GVD radius [m]
  r_max_m: 3.5  # radius cap (lidar range) [m]
  delta_cells: 1.5  # equidistance tolerance [cells]
  distinct_factor: 1  # obstacles distinct when apart > factor * d_min
  hierarchy: true  # dense window on (off: fine step everywhere)
  coverage: true  # coverage map M_c on
  open_space_nodes: true  # nodes of radius r_max in open space
  resample_dense_window: true  # revisit uncovered cells of M_high every cycle
  threads: 1  # threads evaluating a pass's candidates (the nodes do not depend on it)
connectivity:
  cache_capacity: 100000  # LRU connectivity cache entries
  bucket_cells: 16  # invalidation bucket side [cells]
mean_shift:
  quantile: 0.3  # bandwidth quantile q of pairwise distances
  exact_bandwidth_max_nodes: 2000  # exact bandwidth up to this many nodes
  bandwidth_sample_pairs: 200000  # pairs sampled above that
  bandwidth_max_m: 3  # > 0: cap of the quantile bandwidth [m]; 0 = uncapped (paper)
  bandwidth_tolerance: 0.25  # relative drift that triggers a full re-cluster
  bandwidth_recheck_growth: 0.25  # node count growth that triggers a re-estimate
  max_iterations: 50  # mean-shift iterations per seed
  convergence_epsilon_m: 0.001  # convergence step [m]
  merge_fraction: 0.5  # merge centres closer than this * bandwidth
  constrained: true  # connectivity constraint on (off: plain mean shift)
  use_kdtree: true  # KD-tree neighbour search (off: linear scan)
graph:
  join_search_radius_m: 5  # longest straight link joining components [m]
  astar_fallback: true  # bidirectional A* when no GVD link joins components
frontier:
  test: morphological  # one of morphological, naive
  min_overlap_pixels: 5  # unknown/free contact below this: not a frontier
  max_obstacle_ratio: 0.8  # contact share next to obstacles above this: not a frontier
  crop_margin_cells: 1  # crop = GVD disk + this margin [cells]
viewpoint:
  alpha: 1  # weight of heading (direct) / node count (topological) terms
  beta: 1  # weight of the heading term on D_e
  selection: cost  # one of cost, nearest
  tour: true  # extension: first target minimises C + tour_weight * onward tour through the other candidates
  tour_weight: 1  # weight of the onward tour length
  tour_max_candidates: 40  # only the cheapest this many candidates (by C) enter the tour
  pocket_gain_m2: 4  # > 0: stand points seeing less Unknown than this are pockets, deferred [m2]
  pocket_range_m: 3.5  # ray length of that visibility count [m]
  pocket_grab_m: 1  # a pocket this close to the robot is not deferred [m]
  turn_weight: 1  # extension: + this * (first turn time) * v_max, in metres
  switching: true  # re-evaluate and switch targets every tick
  switch_margin: 0.5  # switch only when cheaper by this fraction
  switch_min_s: 20  # ... and by at least this many seconds (estimated) [s]
  same_target_m: 0.6  # a candidate this close continues the current target [m]
  max_failures: 2  # failures before a target is blacklisted
  blacklist_radius_m: 0.5  # blacklist radius [m]
  retry_radius_m: 1  # map changes this close to a blacklist entry count for its retry [m]
  retry_min_cells: 20  # an entry is retried after this many changed cells ...
  retry_backoff_s: 20  # ... and this long after it was blacklisted, doubled per retry [s]
  max_retries: 3  # retries of an entry after map changes (0: blacklisted for the run)
nearest_frontier:
  clearance_margin_m: 0.05  # extra inflation beyond the robot radius [m]
  min_frontier_size_m: 0.3  # smallest frontier group [m]
  blacklist_radius_m: 0.3  # blacklist radius around failed goals [m]
  min_target_distance_m: 0.3  # frontier cells nearer the robot only when no other is left [m]
explore_lite:
  potential_scale: 3  # weight of the distance term
  gain_scale: 1  # weight of the frontier size term
  min_frontier_size_m: 0.75  # smallest frontier group [m]
  progress_timeout_s: 30  # no progress for this long: blacklist [s]
  blacklist_tolerance_cells: 5  # blacklist tolerance [cells]
  explore_lite_units: true  # explore_lite's own cost units
  clearance_margin_m: 0.05  # extra inflation beyond the robot radius [m]
boundary:
  polygon: []  # explore only inside [[x, y], ...] (map frame) [m]; [] = everywhere
sim:
  robot:
    radius_m: 0.105  # footprint disk radius [m], > 0
    v_max_mps: 0.3  # forward speed limit [m/s], > 0
    omega_max_radps: 0.3  # turn rate limit [rad/s], > 0
  lidar:
    fov_rad: 4.71238898038469  # field of view [rad], in (0, 2pi]
    angular_step_rad: 0.017453292519943295  # angle between beams [rad], in (0, fov]
    range_min_m: 0.12  # readings below this are dropped [m], >= 0
    range_max_m: 3.5  # maximum range [m], > range_min
    rate_hz: 5  # scan rate [Hz], > 0
    noise_sigma_m: 0.01  # Gaussian range noise std-dev [m], >= 0
  mapper:
    logodds_hit: 0.85  # added to the hit cell [log-odds], > 0
    logodds_miss: -0.4  # added to each traversed cell [log-odds], < 0
    logodds_min: -2  # lower clamp [log-odds], < 0
    logodds_max: 3.5  # upper clamp [log-odds], > 0
    occupied_threshold: 0  # Occupied when log-odds > this
    hit_extension_m: 0.025  # hit cell taken this far beyond the range [m], < one cell
  follower:
    min_lookahead_m: 0.6  # shortest lookahead (at rest) [m]
    max_lookahead_m: 1.5  # longest lookahead [m]
    lookahead_time_s: 4  # lookahead = speed x this, within the bounds [s]
    rotate_enter_rad: 1.4  # turn in place above this heading error [rad]
    rotate_exit_rad: 1.1  # ... until it falls below this [rad]
    rotate_gain: 2  # omega = gain * error while turning in place [1/s]
    turn_arc_radius_m: 0.55  # widest clear arc of a turn above rotate_enter [m]; 0 = none
    min_turn_radius_m: 0.9  # speed scaled by radius / this on tighter arcs [m]
    clearance_m: 0.05  # kept beyond the radius off seen Occupied cells [m]
    slow_clearance_m: 0  # speed scaled by clearance / this below it [m]; 0 = none
    regulated_min_speed_mps: 0.05  # floor of the curvature and clearance scaling [m/s]
    approach_distance_m: 0.2  # speed scaled by the distance left / this [m]
    approach_min_speed_mps: 0.05  # floor of the approach scaling [m/s]
    goal_tolerance_m: 0.1  # goal reached within this distance [m]
    max_accel_mps2: 0  # forward acceleration limit [m/s^2]; 0 = none
    max_angular_accel_radps2: 0  # turn acceleration limit [rad/s^2]; 0 = none
    reverse: false  # drive backwards along a path behind the robot instead of turning round (a lidar seeing all round)
  episode:
    dt_s: 0.1  # fixed simulation step [s], > 0
    replan_period_s: 1  # planner called at least this often [s], >= dt
    time_limit_s: 500  # exploration time limit [s] (a map's time_limit and --time-limit win)
    coverage_target: 0.95  # success when coverage >= this, in (0, 1]
    no_progress_window_s: 10  # no progress over this long -> failure [s]
    no_progress_distance_m: 0.05  # ... i.e. moved less than this [m]
    no_progress_turn_rad: 0.5  # ... and turned less than this [rad]
    coverage_sample_period_s: 1  # coverage curve period [s], >= dt
    blocked_check_margin_m: 0.025  # path blocked check uses radius minus this [m]
    stuck_wait_s: 0  # a Stuck plan ends the run only after this long of Stuck plans [s]; 0 = at once
    return_home: false  # after exploring, drive back to the start
    return_time_limit_s: 300  # time budget of the return [s]
    return_clearance_m: 0.05  # extra clearance of the return path [m]
    navigation: planner_path  # one of planner_path, own_path
  faults:
    enabled: ""  # fault classes: comma list of dropouts, slow-maps, movers, doors, pose-drift, or all; empty = none
    dropout_rate_hz: 0.02  # dropouts: mean rate of scan losses [1/s], >= 0
    dropout_max_s: 2  # dropouts: a loss lasts uniform (0, this] [s], in (0, 60]
    spurious_probability: 0.002  # dropouts: per-beam chance of a short return, in [0, 1]
    spurious_max_range_m: 1  # dropouts: short returns uniform [range_min, this] [m]
    glass_panels: 4  # dropouts: wall stretches made of glass, >= 0
    glass_panel_length_m: 1.5  # dropouts: length of a glass stretch [m], > 0
    glass_min_incidence_rad: 0.5  # dropouts: glass returns nothing beyond this angle off its normal [rad], in (0, pi/2)
    map_period_s: 5  # slow-maps: the planner's map is refreshed this often [s], >= dt
    mover_count: 3  # movers: people walking about, >= 0
    mover_radius_m: 0.25  # movers: disk radius [m], > 0
    mover_speed_min_mps: 0.5  # movers: slowest walking speed [m/s], > 0
    mover_speed_max_mps: 1.2  # movers: fastest walking speed [m/s], >= the slowest
    mover_pause_max_s: 5  # movers: pause at each goal uniform [0, this] [s], >= 0
    mover_start_clear_m: 2  # movers: start at least this far from the robot [m], >= 0
    door_share: 0.3  # doors: share of the labelled doors that close at times, in [0, 1]
    door_mean_open_s: 240  # doors: mean open interval of such a door [s], > 0
    door_mean_closed_s: 60  # doors: mean closed interval [s], > 0
    door_keep_clear_m: 1  # doors: a door waits to close while the robot or a mover is this near [m], >= 0
    drift_translation_m_per_sqrt_m: 0.01  # pose-drift: forward odometry error per sqrt(m) driven, sideways half [m], >= 0
    drift_heading_rad_per_sqrt_m: 0.005  # pose-drift: heading error per sqrt(m) driven [rad], >= 0
    drift_heading_rad_per_sqrt_rad: 0.01  # pose-drift: heading error per sqrt(rad) turned [rad], >= 0
    drift_correction_period_s: 30  # pose-drift: a loop closure resets the estimate and re-renders the map this often [s], > 0
    drift_jump_rate_hz: 0.002  # pose-drift: mean rate of localisation jumps [1/s], >= 0
    drift_jump_m: 0.2  # pose-drift: a jump moves the estimate this far [m], in [0, 2]
    drift_jump_rad: 0.05  # pose-drift: ... and turns it this much [rad], in [0, pi]
