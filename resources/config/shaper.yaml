# Input shaping of the OTG output (thesis ch. 5, with shared/spec/ERRATA.md), applied to x, y, φ
# of position, velocity and acceleration with one LTI filter. The sample rate is the controller's
# (controller.yaml `rate`). Units: SI. Documented in docs/configuration.md and
# docs/input-shaping.md; the robustness study: dartcatch-cli shaper-robustness --out DIR.

type: zv                 # none | notch | zv | zvd | ei | robust (zv: the thesis's Sect. 7.3
                         # vibration experiment; its catches, Table A.3, ran unshaped —
                         # docs/simulator.md "Fidelity against the thesis")
frequency: 6.0           # design frequency f_0 [Hz] of the frame's x-mode (Eq. 7.7); notch f_n
damping: 0.03            # design damping ratio ζ [1] (Eq. 7.7, conservative; measured 0.037)
max_duration: 1.0        # longest accepted shaper [s] (FIR length / notch 2 % settling)
deadline_margin: 0.03    # a catch whose shaped move cannot end this long before the predicted
                         # impact runs unshaped [s] (issue 16: fast throws); −1 = always shaped
correction_lead: 0.06    # from this long + the shaper's duration before the predicted impact, a
                         # catch's later target changes bypass the shaper [s] (optional); −1 = shaped

notch:
  bandwidth: 10.0        # −3 dB bandwidth Δf [Hz] (Sect. 5.2); β = 1/(1 + tan(πΔf/f_s))

ei:
  tolerance: 0.05        # V_tol [1]: residual vibration at the EI hump (fraction of unshaped)

robust:
  tolerance: 0.05        # V_tol [1]: residual vibration bound over the whole band
  band: 0.30             # δ [1]: the band is [f_0(1−δ), f_0(1+δ)]
  max_stages: 6          # most cascaded ZV stages tried [1] (2^stages impulses at most)
