format: eocal-calibration/2
method: nonlinear
status: calibrated with warnings
parameters_deg:
  pos_yaw: -0.23352784064555354
  pos_pitch: -0.19814425813727024
  pos_roll: -0.12440230144803671
  gimbal_azimuth: 0.49991924977855623
  gimbal_pitch: 0.08466229137366103
std_deg:
  pos_yaw: 0.4325365389253262
  pos_pitch: 0.012896459760899209
  pos_roll: 0.012385385364883407
  gimbal_azimuth: 0.4328206902251447
  gimbal_pitch: 0.012515631006687684
terms:
  gimbal_pitch_index: 0
  gimbal_collimation: 0
  gimbal_axis_tilt: 0
  range_bias_m: 0
  range_scale_ppm: 0
  lever_arm_x_m: 0
  lever_arm_y_m: 0
  lever_arm_z_m: 0
  time_offset_s: 0
estimated: [pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch]
std:
  pos_yaw: 0.4325365389253262
  pos_pitch: 0.012896459760899209
  pos_roll: 0.012385385364883407
  gimbal_azimuth: 0.4328206902251447
  gimbal_pitch: 0.012515631006687684
correlation:
  - [1, 0.08568325061147895, -0.1232077525295833, -0.9994358442381053, 0.002106066684119141]
  - [0.08568325061147895, 1, -0.020842502204832476, -0.08555962296991745, 0.002917694220711028]
  - [-0.1232077525295833, -0.020842502204832476, 1, 0.12380923319232368, -0.0159974409222662]
  - [-0.9994358442381053, -0.08555962296991745, 0.12380923319232368, 1, 0.00113115607440508]
  - [0.002106066684119141, 0.002917694220711028, -0.0159974409222662, 0.00113115607440508, 1]
warnings:
  - "poorly separated: pos_yaw and gimbal_azimuth (1-sigma along their weak direction 0.6122 deg); well determined: pos_yaw + gimbal_azimuth = 0.2661 +/- 0.0145 deg"
outliers: []
verdict:
  cause: "the flight does not separate every term: poorly separated: pos_yaw and gimbal_azimuth (1-sigma along their weak direction 0.6122 deg); well determined: pos_yaw + gimbal_azimuth = 0.2661 +/- 0.0145 deg"
  next: "pos_yaw and gimbal_azimuth separate only when the body tilts: add banked turns (orbits, both directions) or climbs and descents while sighting the point (eocal plan on a scenario of the next flight predicts what it determines)"
  findings:
    - status: calibrated with warnings
      cause: "the flight does not separate every term: poorly separated: pos_yaw and gimbal_azimuth (1-sigma along their weak direction 0.6122 deg); well determined: pos_yaw + gimbal_azimuth = 0.2661 +/- 0.0145 deg"
      next: "pos_yaw and gimbal_azimuth separate only when the body tilts: add banked turns (orbits, both directions) or climbs and descents while sighting the point (eocal plan on a scenario of the next flight predicts what it determines)"
method_requested: both
linear:
  parameters_deg:
    pos_yaw: -0.2517640178528868
    pos_pitch: -0.19711397644940687
    pos_roll: -0.12542204072186913
    gimbal_azimuth: 0.5204541967427468
    gimbal_pitch: 0.0837758554823499
  std_deg:
    pos_yaw: 0.4359872288357414
    pos_pitch: 0.012914892497817186
    pos_roll: 0.012287408669601258
    gimbal_azimuth: 0.43628360693717655
    gimbal_pitch: 0.012549719777108196
  fit_after:
    n: 160
    rms_m: 18.74892183786245
    mean_m: 0.31389075863642735
    sigma:
      lon_deg: 0.00013315620162340636
      lat_deg: 0.0001036973538544624
      alt_m: 10.401827333529186
    mean:
      lon_deg: -9.287050122454855e-07
      lat_deg: 7.463800932985363e-07
      alt_m: 0.2937435401310459
    horizontal_rms_m: 15.596081447358355
    sigma_enu_m:
      east: 10.507954041029421
      north: 11.5242529059289
      up: 10.401828661621039
    mean_enu_m:
      east: -0.07328985151353998
      north: 0.08295747165457297
      up: 0.29372446939122365
variance_factor: 0.9962362163561803
degrees_of_freedom: 475
solver: "Ceres Solver Report: Iterations: 3, Initial cost: 2.363111e+02, Final cost: 2.362818e+02, Termination: CONVERGENCE"
rejection_rounds: 0
control_points_adjusted:
  - id: P1
    lat_deg: 44.95176397851697
    lon_deg: 124.57973886856566
    height_m: 154.99696463700366
    shift_east_m: -0.0024806356938493505
    shift_north_m: 0.008725869914908495
    shift_up_m: -0.0030353635066035496
    std_east_m: 0.19865558673533001
    std_north_m: 0.19877366843363078
    std_up_m: 0.1976761405731778
    survey_sigma_m: 0.2
  - id: P3
    lat_deg: 44.95239431692247
    lon_deg: 124.58096105733408
    height_m: 155.0153787727846
    shift_east_m: -0.003366940359062644
    shift_north_m: -0.009232702132345729
    shift_up_m: 0.015378773105979002
    std_east_m: 0.19866778391891865
    std_north_m: 0.1987591188446794
    std_up_m: 0.19762336020617188
    survey_sigma_m: 0.2
priors:
  default: 200 characteristic sizes, zero mean, on every estimated term without a prior of its own
  terms:
    pos_yaw:
      prior: default
      prior_mean: 0
      prior_std: 10
      posterior: -0.23352784064555354
      posterior_std: 0.4325365389253262
      prior_share: 0.003742142419519312
      unit: deg
    pos_pitch:
      prior: default
      prior_mean: 0
      prior_std: 10
      posterior: -0.19814425813727024
      posterior_std: 0.012896459760899209
      prior_share: 2.921519194087896e-05
      unit: deg
    pos_roll:
      prior: default
      prior_mean: 0
      prior_std: 10
      posterior: -0.12440230144803671
      posterior_std: 0.012385385364883407
      prior_share: 5.886250935871473e-05
      unit: deg
    gimbal_azimuth:
      prior: default
      prior_mean: 0
      prior_std: 10
      posterior: 0.49991924977855623
      posterior_std: 0.4328206902251447
      prior_share: 0.003742145369851513
      unit: deg
    gimbal_pitch:
      prior: default
      prior_mean: 0
      prior_std: 10
      posterior: 0.08466229137366103
      posterior_std: 0.012515631006687684
      prior_share: 1.5775155531860818e-06
      unit: deg
model_check:
  test: score (Lagrange multiplier), chi-square 1 dof, scaled by the variance factor
  sightings: kept
  variance_factor: 0.9962362163561803
  tested: 8
  family_p: 0.001
  threshold_p: 0.000125
  terms:
    gimbal_pitch_index:
      status: tested
      score: 0.5294167448176921
      p_value: 0.46685217530905176
      flagged: false
      correlation: 0.27825774580082213
      one_step_estimate: 0.007974252477607026
      one_step_std: 0.010959510202906633
      unit: deg
    gimbal_collimation:
      status: tested
      score: 3.516050946129604
      p_value: 0.06077709940202969
      flagged: false
      correlation: 0.9949599257809545
      one_step_estimate: 0.2017781879068399
      one_step_std: 0.10760851493097966
      unit: deg
    gimbal_axis_tilt:
      status: tested
      score: 3.621177977478133
      p_value: 0.05704846620784859
      flagged: false
      correlation: 0.9741852939403699
      one_step_estimate: 0.13704529864823248
      one_step_std: 0.07201769320030242
      unit: deg
    range_bias_m:
      status: tested
      score: 1.5948456967823235
      p_value: 0.20663518283810728
      flagged: false
      correlation: 0.052231072414977285
      one_step_estimate: 1.1373383582951724
      one_step_std: 0.900596699666006
      unit: m
    range_scale_ppm:
      status: tested
      score: 1.7086786419880948
      p_value: 0.19115689972829336
      flagged: false
      correlation: 0.0511348526723505
      one_step_estimate: 259.29600323552813
      one_step_std: 198.36526518350036
      unit: ppm
    lever_arm_x_m:
      status: tested
      score: 0.4765844111916392
      p_value: 0.4899735249542034
      flagged: false
      correlation: 0.782695656895795
      one_step_estimate: 0.9542234992070042
      one_step_std: 1.3822296068495135
      unit: m
    lever_arm_y_m:
      status: tested
      score: 1.939609343392296
      p_value: 0.16371095726286197
      flagged: false
      correlation: 0.7126187977685755
      one_step_estimate: -1.7215388273965668
      one_step_std: 1.2361173108643169
      unit: m
    lever_arm_z_m:
      status: tested
      score: 0.08776575838653831
      p_value: 0.7670369814220659
      flagged: false
      correlation: 0.24766106728329138
      one_step_estimate: 0.26227868474741994
      one_step_std: 0.8853203400722955
      unit: m
    time_offset_s:
      status: "not tested: needs motion columns"
      why: the measurements have no velocity and rate columns (vel_*_mps, *_rate_dps)
condition_number: 3658.7281531562153
observability:
  condition_number: 3658.7281531562153
  weak_directions:
    - direction:
        pos_yaw: -0.7068737200368319
        pos_pitch: -0.0017960522737083553
        pos_roll: 0.0024847016865562014
        gimbal_azimuth: 0.7073331208469379
        gimbal_pitch: -2.297782364467111e-05
      std_sizes: 12.243170674558773
      determined:
        - combination: pos_yaw + gimbal_azimuth
          value_deg: 0.2660667200981377
          std_deg: 0.014513524354178733
fit:
  n: 160
  before:
    n: 160
    rms_m: 29.91170350403494
    mean_m: 12.715517829766418
    sigma:
      lon_deg: 0.0001794737289169712
      lat_deg: 0.00016031082726616244
      alt_m: 14.66379309937991
    mean:
      lon_deg: -9.084025346861379e-05
      lat_deg: 9.425569958080844e-05
      alt_m: 0.7549847323931644
    horizontal_rms_m: 26.059799933707986
    sigma_enu_m:
      east: 14.1630610946767
      north: 17.81590303247245
      up: 14.663795975128085
    mean_enu_m:
      east: -7.1686276874453
      north: 10.474982063453556
      up: 0.7549314725367983
  after:
    n: 160
    rms_m: 18.749346999559414
    mean_m: 0.33119607316118727
    sigma:
      lon_deg: 0.00013307616864825962
      lat_deg: 0.00010374808777879096
      alt_m: 10.40218718641332
    mean:
      lon_deg: -1.6961067800639796e-06
      lat_deg: 2.478885327517704e-07
      alt_m: 0.3017071901722854
    horizontal_rms_m: 15.596200522741345
    sigma_enu_m:
      east: 10.501638260631156
      north: 11.529891130048421
      up: 10.402188541027742
    mean_enu_m:
      east: -0.13384938126725124
      north: 0.027558315812449618
      up: 0.3016881191584213
  linear:
    n: 160
    rms_m: 18.74892183786245
    mean_m: 0.31389075863642735
    sigma:
      lon_deg: 0.00013315620162340636
      lat_deg: 0.0001036973538544624
      alt_m: 10.401827333529186
    mean:
      lon_deg: -9.287050122454855e-07
      lat_deg: 7.463800932985363e-07
      alt_m: 0.2937435401310459
    horizontal_rms_m: 15.596081447358355
    sigma_enu_m:
      east: 10.507954041029421
      north: 11.5242529059289
      up: 10.401828661621039
    mean_enu_m:
      east: -0.07328985151353998
      north: 0.08295747165457297
      up: 0.29372446939122365
  nonlinear:
    n: 160
    rms_m: 18.749346999559414
    mean_m: 0.33119607316118727
    sigma:
      lon_deg: 0.00013307616864825962
      lat_deg: 0.00010374808777879096
      alt_m: 10.40218718641332
    mean:
      lon_deg: -1.6961067800639796e-06
      lat_deg: 2.478885327517704e-07
      alt_m: 0.3017071901722854
    horizontal_rms_m: 15.596200522741345
    sigma_enu_m:
      east: 10.501638260631156
      north: 11.529891130048421
      up: 10.402188541027742
    mean_enu_m:
      east: -0.13384938126725124
      north: 0.027558315812449618
      up: 0.3016881191584213
inputs:
  measurements:
    path: examples/flight/measurements.csv
    rows: 160
    sha256: 8dff22f695caef9a530e4f920e0eb4612cb1fa7240f2351936855f0c31ce0c03
  control_points:
    path: examples/flight/control_points.csv
    rows: 2
    sha256: 53a9fcf848c64f924cea194f4a6cc535e4d9d05cfad5c53b069db7d073d049e4
noise: {lat_deg: 1e-04, lon_deg: 0.00012000000000000002, height_m: 10, roll_deg: 0.02, pitch_deg: 0.02, yaw_deg: 0.05, gimbal_azimuth_deg: 0.027, gimbal_pitch_deg: 0.027, range_m: 5}
options:
  method: both
  loss: huber
  loss_scale: 3
  holdout_routes:
    []
  tie_targets: false
  estimate: pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch
  default_prior: 200 characteristic sizes on each estimated term, zero mean (10 deg for an angle)
eocal_version: 0.1.0
