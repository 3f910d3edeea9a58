# Section 4.5.2, image-based visual servoing with a delayed camera (Figures 4.7-4.8).
#   target:  four points in N at [0.1, -0.1, 0], [0.2, 0.2, 0], [-0.3, 0.3, 0], [-0.4, -0.4, 0] m (the ground, z = 0);
#            desired image positions: the points seen from 1 m straight above with yaw 0 (Camera defaults).
#   cam:     downward Pixy-like camera (f = 208 px, 320 x 200, Section 2.2) at 50 Hz (its step), camera frame =
#            body frame; virtual image plane (2.14), moments (2.16), features q (2.17), alpha.
#   ibvs:    u = K (x - x*) with K = [2I, -I] in the coordinates (4.46)-(4.47), the unknown-lambda predictor
#            (4.23)-(4.25) with the K~_e printed in Section 4.5.2, lambda = 1/z* in [0.95, 1.05], estimate 1.05;
#            yaw from alpha; when points leave the image it holds a level attitude and hover thrust (mode 1).
#   link:    the camera features reach the controller D = 0.2 s late (processing latency).
#   plant:   ideal attitude (the model the analysis of Section 4.3.1 is proved on); the thesis gives no initial
#            pose, so the vehicle starts at [0.3, -0.2, -1.5] m with yaw 0.2 rad.
#   lambda:  to study another lambda (= 1/z*), scale the target: --set cam.points=[[...]] with points / lambda,
#            or use the campaign of issue 6.
name: section-4.5.2-visual-servoing
thesis: Section 4.5.2, Figures 4.7-4.8, (4.23)-(4.25), (4.29), (4.46)-(4.47)
stop_time: 30.0
base_step: 0.01
algorithm: gauss-seidel
seed: 452
divergence_limit: 1.0e3

components:
  cam:
    fmu: Camera
    step: 0.02
    parameters:
      n_points: 4
      points: [[0.1, -0.1, 0.0], [0.2, 0.2, 0.0], [-0.3, 0.3, 0.0], [-0.4, -0.4, 0.0]]
  ibvs:
    fmu: IbvsController
    parameters:
      delay: 0.2
      lambda_estimate: 1.05
      predictor_enabled: true
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.3, -0.2, -1.5], eta0: [0.0, 0.0, 0.2]}

connections:
  - {from: plant.p, to: cam.p}
  - {from: plant.eta, to: cam.eta}
  # the delayed camera link
  - {from: cam.q, to: ibvs.q, delay: 0.2}
  - {from: cam.features_valid, to: ibvs.features_valid, delay: 0.2, initial: 1.0}
  - {from: cam.alpha, to: ibvs.alpha, delay: 0.2}
  # on-board signals
  - {from: plant.v, to: ibvs.v}
  - {from: plant.eta, to: ibvs.eta}
  - {from: "plant.eta_dot[3]", to: ibvs.psi_dot}
  - {from: ibvs.T, to: plant.T}
  - {from: ibvs.phi_d, to: "plant.eta_cmd[1]"}
  - {from: ibvs.theta_d, to: "plant.eta_cmd[2]"}
  - {from: ibvs.psi_d_out, to: "plant.eta_cmd[3]"}

record:
  interval: 0.02
  variables: [plant.p, plant.eta, cam.q, cam.alpha, cam.features_valid, cam.n_visible, cam.yv1, cam.yv2,
              cam.q_star, ibvs.mode, ibvs.T, ibvs.phi_d, ibvs.theta_d]
