$schema: "https://json-schema.org/draft/2020-12/schema"
title: nongauss study configuration
description: >
  Every key of the study, with its type, range and default. The defaults are the
  study of Starck, Aghanim & Forni (2004); config/config.yaml spells them out.
  Unknown keys are errors, so a typo'd key never goes silently unused.
type: object
additionalProperties: false
properties:
  map:
    description: Geometry of the simulated flat-sky maps (periodic torus).
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_pixels:
        description: Side of the square maps, in pixels.
        type: integer
        minimum: 64
        maximum: 8192
        default: 500
      pixel_arcmin:
        description: Pixel side, in arcminutes.
        type: number
        exclusiveMinimum: 0
        maximum: 60
        default: 1.5
  realisations:
    description: Number of CMB (and KSZ) realisations, and hence of each mixture. At least 3, so that the twins' scatter and the bootstrap errors can be estimated (with 2 every resample of two distinct realisations is the sample itself and every error is 0). At most 10 000, the most whose workflow is planned in well under a minute (its dry run takes 26 s and 0.46 GB, 414 jobs in batches of a hundred; docs/costs.md); more realisations are more studies with other root seeds.
    type: integer
    minimum: 3
    maximum: 10000
    default: 100
  root_seed:
    description: Root of every SeedSequence; the spawn key is the output's identity.
    type: integer
    minimum: 0
    default: 20040109
  alphas:
    description: Mixing ratios alpha of D2 and D3 (power fraction of the inflationary CMB).
    type: array
    minItems: 1
    uniqueItems: true
    items:
      type: number
      minimum: 0
      maximum: 1
    default: [0.82]
  boundary:
    description: >
      Boundary mode of every transform: mirror (numpy 'reflect', the 2004 code),
      edge (repeat the edge sample, today's Sparse2D) or periodic (exact on the torus;
      only for maps that wrap: on an observed map the wrap edge is a line every
      directional transform detects).
    type: string
    enum: [mirror, edge, periodic]
    default: mirror
  cosmology:
    description: WMAP first-year power-law LCDM (Spergel et al. 2003), for CAMB and the cluster model.
    type: object
    additionalProperties: false
    default: {}
    properties:
      h:
        description: Hubble parameter H0 / (100 km/s/Mpc).
        type: number
        minimum: 0.3
        maximum: 1.2
        default: 0.72
      ombh2:
        description: Physical baryon density Omega_b h^2.
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.024
      omch2:
        description: Physical cold dark matter density Omega_c h^2.
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.116
      tau:
        description: Optical depth to reionisation.
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.166
      ns:
        description: Scalar spectral index.
        type: number
        minimum: 0.8
        maximum: 1.2
        default: 0.99
      sigma8:
        description: Amplitude of matter fluctuations; A_s is tuned to give it.
        type: number
        minimum: 0.3
        maximum: 1.5
        default: 0.9
      t_cmb:
        description: CMB temperature today, in kelvin.
        type: number
        minimum: 2.0
        maximum: 3.0
        default: 2.725
      lmax:
        description: Largest multipole of the CAMB spectrum (the map's Nyquist l must not exceed it).
        type: integer
        minimum: 500
        maximum: 20000
        default: 8000
      lensed:
        description: A Gaussian CMB with CAMB's lensed C_l instead of the unlensed ones (the lensed spectrum, none of lensing's non-Gaussianity; cmb.lensed lenses the map itself).
        type: boolean
        default: false
  cmb:
    description: The primary CMB map (beyond the paper; docs/simulations.md, "Lensed CMB").
    type: object
    additionalProperties: false
    default: {}
    properties:
      lensed:
        description: Remap the unlensed CMB by a lensing potential drawn with CAMB's C_l^phiphi and C_l^Tphi, T(x + grad phi), exact on the band-limited field (false, the paper's unlensed CMB; needs cosmology.lensed false).
        type: boolean
        default: false
  transforms:
    description: One section per multi-scale transform (docs/transforms.md); keys are the transforms' own arguments. A transform added by a plugin (see plugins) has a section of its own, checked by the schema it registers.
    type: object
    additionalProperties:
      type: object
    default: {}
    properties:
      owt:
        description: Decimated bi-orthogonal 7/9 wavelet, paper section 2.1 (table name "owt").
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_scales:
            description: Number of levels J (three detail bands each).
            type: integer
            minimum: 1
            maximum: 10
            default: 5
          wavelet:
            description: PyWavelets name; rbio4.4 is the reference 7/9 bank (7-tap analysis low-pass).
            type: string
            default: rbio4.4
      atrous:
        description: Isotropic a trous wavelet (starlet), paper section 2.2 (table name "atrous").
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_scales:
            description: Number of detail bands J (the coarse plane is not analysed).
            type: integer
            minimum: 1
            maximum: 10
            default: 5
      ridgelet:
        description: Local ridgelet transform, paper section 2.3 (table names "ridgelet<B>").
        type: object
        additionalProperties: false
        default: {}
        properties:
          block_sizes:
            description: Block sides B, one transform each (the paper - 16 and 32).
            type: array
            minItems: 1
            uniqueItems: true
            items:
              type: integer
              minimum: 8
              maximum: 512
            default: [16, 32]
          overlap:
            description: Blocks overlap by half (step ceil(B/2)); false gives step B.
            type: boolean
            default: true
          normalise:
            description: Divide each coefficient by the MAD of its (scale, direction, position) over blocks.
            type: boolean
            default: true
          exclude_border:
            description: Leave the first and last block row and column out of the statistics.
            type: boolean
            default: true
      curvelet:
        description: First-generation curvelets, paper section 2.4 (table name "curvelet").
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_scales:
            description: Starlet detail planes J analysed by ridgelets.
            type: integer
            minimum: 1
            maximum: 8
            default: 5
          min_block_size:
            description: B_min; plane j uses blocks of B_min 2^floor(j/2) + 1 pixels (17, 33, 33, 65, 65).
            type: integer
            minimum: 8
            maximum: 256
            default: 16
          overlap:
            description: As for the ridgelets.
            type: boolean
            default: true
          normalise:
            description: MAD renormalisation, independently for each plane j.
            type: boolean
            default: true
          exclude_border:
            description: As for the ridgelets.
            type: boolean
            default: true
  ksz:
    description: Kinetic SZ of galaxy clusters (docs/simulations.md).
    type: object
    additionalProperties: false
    default: {}
    properties:
      gas_fraction:
        description: Gas mass fraction f_gas of the clusters (the map's power scales as its square).
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
      mass_min:
        description: Smallest cluster mass, Msun/h.
        type: number
        exclusiveMinimum: 0
        default: 1.0e+13
      mass_max:
        description: Largest cluster mass, Msun/h (above mass_min).
        type: number
        exclusiveMinimum: 0
        default: 5.0e+15
      z_min:
        description: Smallest cluster redshift.
        type: number
        exclusiveMinimum: 0
        default: 0.01
      z_max:
        description: Largest cluster redshift (above z_min).
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 5.0
      mass_function:
        description: Halo mass function (colossus press74 or sheth99).
        type: string
        enum: [press_schechter, sheth_tormen]
        default: press_schechter
      core_ratio:
        description: Concentration p = R_vir / r_c of the beta-model gas.
        type: number
        exclusiveMinimum: 1
        maximum: 100
        default: 10
  strings:
    description: Cosmic strings, Kaiser-Stebbins segment model (docs/simulations.md).
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_maps:
        description: >
          Number of string maps; mixture i uses string map i mod n_maps. null: one per
          realisation (the paper shared 3: config/paper.yaml).
        type: [integer, "null"]
        minimum: 1
        maximum: 100000
        default: null
      per_hubble_volume:
        description: Strings per Hubble volume N_H.
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 10
      speed:
        description: String speed v, in units of c (gamma v = 0.75 for 0.6).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.6
      g_mu:
        description: String tension G mu (sets the maps' amplitude before any normalisation).
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-03
        default: 1.0e-6
      segment_length:
        description: >
          A segment's length in Hubble lengths (its imprint's width stays one Hubble
          length); rho t^2 / mu = per_hubble_volume x segment_length.
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1.0
      z_start:
        description: >
          Redshift of the earliest string slice (a network of finite dynamic range); null:
          last scattering, the whole history.
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1089
        default: null
      normalisation:
        description: >
          cmb_variance: one factor for the whole string ensemble so that its mean pixel
          variance equals the expected CMB pixel variance (the paper's alpha convention);
          g_mu: use the maps as simulated for g_mu.
        type: string
        enum: [cmb_variance, g_mu]
        default: cmb_variance
  statistics:
    description: The reduction over realisations (paper section 4.2).
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_bootstrap:
        description: Bootstrap resamples of the realisations for the errors of the normalised kurtosis and the products.
        type: integer
        minimum: 10
        maximum: 100000
        default: 1000
      component_twins:
        description: Also give every CMB, KSZ and string map a Gaussian twin, for the components' normalised kurtosis (costs one more analysis per map).
        type: boolean
        default: false
  sources:
    description: Extragalactic point sources, radio (de Zotti et al. 2005) and dusty (Bethermin et al. 2011) galaxies, Poisson-placed, added to every mixture at instrument.frequency_ghz; those at or above the flux cut are masked (beyond the paper; docs/simulations.md, "Point sources"). Off by default.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Add the sources to D1-D3 (and to their twins' spectrum).
        type: boolean
        default: false
      flux_cut_mjy:
        description: Sources at or above this flux (mJy) are cut out by holes of hole_radius_beams beam widths; null, the instrument preset's cut (or no holes without a preset).
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 100000
        default: null
      flux_min_mjy:
        description: Sources below this flux (mJy) are too many to draw one by one; their Poisson power is added as white noise of the same C_l.
        type: number
        minimum: 0.001
        maximum: 10
        default: 0.1
      radio_scale:
        description: Amplitude of the radio counts (1, the published model).
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1.0
      dusty_scale:
        description: Amplitude of the dusty-galaxy counts (1, the published model; SPT's measured Poisson power at 150 GHz asks for about 0.45).
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1.0
      hole_radius_beams:
        description: Radius of a bright source's hole in beam FWHMs (at least one pixel).
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 2.0
  tsz:
    description: The thermal SZ left after component separation, of the very clusters of each realisation's KSZ map (beyond the paper; docs/simulations.md, "Thermal SZ residual").
    type: object
    additionalProperties: false
    default: {}
    properties:
      residual:
        description: Fraction of the clusters' thermal SZ left in D1-D3 (0, none).
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
  false_detections:
    description: The false-detection table (results/tables/false_detections.csv and .md) of string-free skies, cumulative - lensed CMB, + KSZ, + sources, + tSZ residual, + the instrument's beam and noise - against Gaussian twins and a realistic null (beyond the paper; config/contaminants.yaml; docs/science.md). Off by default.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Make the table.
        type: boolean
        default: false
      maps:
        description: Realisations of each sky (each with one twin, and as many null simulations).
        type: integer
        minimum: 3
        maximum: 10000
        default: 50
  limits:
    description: The Gmu-limits study (results/<results_dir>/tables/gmu_limits.csv and .md, figures/gmu_limits.png) - strings injected at a Gmu grid into simulated skies of each instrument, with and without contaminants (beyond the paper; config/limits.yaml; docs/limits.md). Off by default.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Run the limits study.
        type: boolean
        default: false
      instruments:
        description: Instrument presets, or none (a noiseless single patch).
        type: array
        minItems: 1
        items:
          type: string
          enum: [none, planck_143, act_dr6, spt3g, so_lat, cmb_s4]
        default: [none, planck_143, act_dr6, spt3g, so_lat, cmb_s4]
      contaminants:
        description: Each instrument with contaminants (lensed CMB, KSZ, sources below its cut) and/or without (the Gaussian unlensed CMB and noise).
        type: array
        minItems: 1
        items:
          type: boolean
        default: [true, false]
      sims:
        description: Simulations per case (half train the combined statistic, half calibrate it).
        type: integer
        minimum: 20
        maximum: 100000
        default: 40
      g_mu_min:
        description: Smallest Gmu of the grid.
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-4
        default: 1.0e-8
      g_mu_max:
        description: Largest Gmu of the grid.
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-4
        default: 1.0e-6
      points:
        description: Log-spaced points of the grid (17, eight a decade over two decades; every other one is the coarse grid kept beside).
        type: integer
        minimum: 3
        maximum: 200
        default: 17
  instrument:
    description: A telescope's Gaussian beam, white noise, atmospheric 1/f and depth, applied to the mixtures D1-D3 before their twins are made (beyond the paper; 0 = off, the paper's study). A preset sets beam, noise, knee, frequency and flux cut from a published specification (docs/simulations.md, "Instruments").
    type: object
    additionalProperties: false
    default: {}
    properties:
      preset:
        description: An instrument preset (planck_143, act_dr6, spt3g, so_lat, cmb_s4), whose values replace beam_fwhm_arcmin, noise_uk_arcmin, knee_ell, knee_index and frequency_ghz (give those or a preset, not both); null, the keys below.
        type: [string, "null"]
        default: null
      frequency_ghz:
        description: The map's frequency, GHz (the sources' fluxes and the thermal SZ's sign depend on it).
        type: number
        minimum: 90
        maximum: 230
        default: 150
      knee_ell:
        description: Multipole of the atmospheric 1/f knee, N_l = N_white (1 + (knee_ell / l)^knee_index); 0, white noise.
        type: number
        minimum: 0
        maximum: 20000
        default: 0
      knee_index:
        description: Index of the 1/f noise (positive; SO's alpha_knee = -3.5 is 3.5 here).
        type: number
        minimum: 0
        maximum: 10
        default: 0
      hits:
        description: The depth (hit-count) map that modulates the noise, variance proportional to 1/hits at the noise level of the mean depth - uniform, smooth (deepest at the centre, a tenth in the corners) or the path of a .npy file of the map's shape, finite and > 0.
        type: string
        minLength: 1
        default: uniform
      beam_fwhm_arcmin:
        description: Full width at half maximum of the Gaussian beam, arcmin (0 = no beam).
        type: number
        minimum: 0
        maximum: 120
        default: 0
      noise_uk_arcmin:
        description: White-noise level, uK arcmin (0 = no noise).
        type: number
        minimum: 0
        maximum: 10000
        default: 0
  comparison:
    description: Studies whose detection limits results/tables/comparison.md and figures/detection_by_study.png put side by side, as label -> results_dir; each must be this study or one already run (empty, the default - no comparison).
    type: object
    default: {}
    additionalProperties:
      type: string
      minLength: 1
      pattern: "^[A-Za-z0-9_./-]+$"
  plugins:
    description: Python modules to import before anything runs, each registering transforms or components (nongauss.registry; docs/extending.md). Every job of the workflow imports them too. Absent by default.
    type: array
    items:
      type: string
      pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*$"
  mask:
    description: A mask of point-source holes and a survey edge, drawn once from the root seed and applied to every map and twin of the study when enabled, and the rules by which masked maps are analysed (the study's, and nongauss analyse --mask's); docs/masks.md. Off by default.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Apply the study's mask to every map and twin.
        type: boolean
        default: false
      holes:
        description: Number of circular holes (point sources cut out), at uniform positions.
        type: integer
        minimum: 0
        maximum: 100000
        default: 200
      radius_arcmin:
        description: Smallest and largest hole radius, arcminutes (radii uniform between them).
        type: array
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 600
        minItems: 2
        maxItems: 2
        default: [3.0, 10.0]
      edge_arcmin:
        description: Width of the survey edge, the unobserved strip along the map's last columns, arcminutes (0, none).
        type: number
        minimum: 0
        maximum: 600
        default: 30.0
      fill:
        description: How masked pixels are filled before the transforms (diffusion, harmonic inpainting; or mean, the observed mean).
        enum: [diffusion, mean]
        default: diffusion
      max_masked_weight:
        description: Largest share of an OWT or à trous coefficient's filter weight allowed on masked pixels (0, its support may not touch one).
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
      min_observed_fraction:
        description: Smallest observed fraction of a ridgelet or curvelet block for the block to count (1, the default, keeps only fully observed blocks, which disturbs Gaussian maps least; docs/masks.md).
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0
  paper_study:
    description: Run the paper's study (maps, mixtures, tables, figures, summary); false with false_detections or limits enabled runs only those.
    type: boolean
    default: true
  ignore_memory_limit:
    description: Run even when the jobs' estimated peak memory (nongauss.limits) times the cores exceeds this machine's available memory, which is otherwise refused before any job. Changes no output.
    type: boolean
    default: false
  results_dir:
    description: Folder of every output (presets use their own, so that runs sit side by side).
    type: string
    minLength: 1
    pattern: "^[A-Za-z0-9_./-]+$"
    default: results
