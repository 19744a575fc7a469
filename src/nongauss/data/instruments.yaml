# Instrument presets for temperature maps near 150 GHz (nongauss.sims.noise; docs/simulations.md,
# "Instruments"). Each from its published specification; what a paper does not give is said.
#   beam_fwhm_arcmin   Gaussian beam, full width at half maximum
#   noise_uk_arcmin    white-noise level in temperature, at the survey's mean depth
#   knee_ell, knee_index   atmospheric 1/f: N_l = N_white (1 + (knee_ell / l)^knee_index); 0: none
#   area_deg2          the survey's area used for science
#   flux_cut_mjy       sources at or above it are masked (the survey's own cut where published)
#   frequency_ghz      the band's centre
planck_143:
  title: Planck 143 GHz
  reference: >-
    Planck 2018 results I (A&A 641, A1, 2020), Table 4: FWHM 7.3', 0.55 uK_CMB deg (33 uK arcmin)
    in temperature; no atmosphere. Area: the U73 mask of the Planck 2013 non-Gaussianity
    searches (f_sky 0.73; Planck 2013 XXV). Flux cut: 90 % completeness of the PCCS2 at 143 GHz,
    177 mJy (Planck 2015 XXVI, Table 1).
  beam_fwhm_arcmin: 7.3
  noise_uk_arcmin: 33.0
  knee_ell: 0
  knee_index: 0
  area_deg2: 30115
  flux_cut_mjy: 177
  frequency_ghz: 143
act_dr6:
  title: ACT DR6 f150
  reference: >-
    ACT DR6 maps (Naess et al. 2025, arXiv:2503.14451): f150 beam FWHM 1.4', median
    white-noise depth about 15 uK arcmin over about 19,000 deg2. Temperature 1/f knee near
    l = 3000 with index 3.5, as in the DR4 noise spectra (Choi et al. 2020, JCAP 12, 045).
    Flux cut 15 mJy at f150, as the ACT power-spectrum analyses mask.
  beam_fwhm_arcmin: 1.4
  noise_uk_arcmin: 15.0
  knee_ell: 3000
  knee_index: 3.5
  area_deg2: 19000
  flux_cut_mjy: 15
  frequency_ghz: 150
spt3g:
  title: SPT-3G main field, 150 GHz
  reference: >-
    SPT-3G main field (Dutcher et al. 2021, PRD 104, 022003; Balkenhol et al. 2023, PRD 108,
    023510): 1,500 deg2, 150 GHz beam FWHM 1.2', temperature depth about 2.5 uK arcmin once
    the 2019-2023 seasons are coadded, 1/f knee near l = 1200 with index 3 (the South Pole's
    atmosphere). Flux cut 6.4 mJy at 150 GHz, as the SPT secondary-anisotropy analyses
    (Reichardt et al. 2021, ApJ 908, 199).
  beam_fwhm_arcmin: 1.2
  noise_uk_arcmin: 2.5
  knee_ell: 1200
  knee_index: 3.0
  area_deg2: 1500
  flux_cut_mjy: 6.4
  frequency_ghz: 150
so_lat:
  title: Simons Observatory LAT baseline, 145 GHz
  reference: >-
    The Simons Observatory science goals (Ade et al. 2019, JCAP 02, 056), Table 1 and section
    2: LAT 145 GHz beam FWHM 1.4', baseline white noise 10 uK arcmin in temperature, l_knee
    1000 and alpha_knee -3.5 (here the index 3.5), f_sky 0.4 (16,500 deg2). Flux cut: 5 sigma
    of the matched filter for this beam and noise on the lensed CMB and the confusion of the
    fainter sources, 4.7 mJy (our computation: nongauss.sims.noise.detection_flux_cut_mjy).
  beam_fwhm_arcmin: 1.4
  noise_uk_arcmin: 10.0
  knee_ell: 1000
  knee_index: 3.5
  area_deg2: 16500
  flux_cut_mjy: 4.7
  frequency_ghz: 145
cmb_s4:
  title: CMB-S4 wide survey, 150 GHz
  reference: >-
    CMB-S4 Science Case, Reference Design and Project Plan (Abazajian et al. 2019,
    arXiv:1907.04473), wide-field survey: 150 GHz beam FWHM 1.4', about 2 uK arcmin in
    temperature, f_sky 0.6 (24,700 deg2), the same atmosphere as the Simons Observatory
    (l_knee 1000, index 3.5). Flux cut: 5 sigma of the matched filter with the confusion of
    the fainter sources, 2.3 mJy (our computation: nongauss.sims.noise.detection_flux_cut_mjy).
  beam_fwhm_arcmin: 1.4
  noise_uk_arcmin: 2.0
  knee_ell: 1000
  knee_index: 3.5
  area_deg2: 24700
  flux_cut_mjy: 2.3
  frequency_ghz: 150
