<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="OctorotorFtc" instantiationToken="{d5c56501-2977-c78f-67da-4198c665b379}" description="Fault-tolerant octorotor controller (SPEC §4-§7): outer-loop PID, fault-estimation observer, linear feedback, fault compensation, adaptive integral sliding mode and control allocation; also FTC-I, FTC-II and a nominal controller" author="octoftc" version="0.1.0" generationTool="octoftc fmi-core 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="octorotor_ftc" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.s2">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages from the model (initialization, parameter changes, events)"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error (always sent when a logger exists)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal (always sent when a logger exists)"/>
    <Category name="logCalls" description="A trace line for every FMI function call"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="25" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="y" valueReference="100" description="Measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r} (connect the plant&apos;s y[i]); held over the step (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="input" variability="continuous" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="ref" valueReference="200" description="Reference {x position, y position, altitude z, yaw angle ψ} (used only when use_builtin_reference = false) (element units: m, m, m, rad)" causality="input" variability="continuous" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Omega_cmd" valueReference="300" description="Commanded speed of rotor {1, 2, 3, 4, 5, 6, 7, 8}: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" unit="rad/s" min="0" nominal="450" initial="calculated">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="u" valueReference="400" description="Commanded {u_z = τz/m − g, the roll torque τφ, the pitch torque τθ, the yaw torque τψ} of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n) (element units: m/s2, N.m, N.m, N.m)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fa_hat" valueReference="500" description="Estimated actuator fault on {u_z = τz/m − g, the roll torque τφ, the pitch torque τθ, the yaw torque τψ} (0 for ftc1 and nominal, which have no estimator) (element units: m/s2, N.m, N.m, N.m)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fs_hat" valueReference="600" description="Estimated sensor fault on the measured {z, φ, θ, ψ} (the position and angle sensors; the rate sensors are taken as healthy, D4) (element units: m, rad, rad, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="x_hat" valueReference="700" description="Estimated {altitude z, roll angle φ, pitch angle θ, yaw angle ψ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r} of x_p (the raw measurement for ftc1 and nominal) (element units: m, rad, rad, rad, m/s, rad/s, rad/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="delta" valueReference="800" description="Sliding variable δ of (32) on channel {z, φ, θ, ψ} (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel&apos;s rate unit)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="rho_bar" valueReference="900" description="Adaptive sliding gain ρ̄ of (34), with a dead-zone and a cap (D15)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="att_cmd" valueReference="1000" description="Outer-loop {roll φ, pitch θ}_r command of the PID on x and y, clamped to ±attitude_limit, before the command filter" causality="output" variability="continuous" unit="rad" initial="calculated">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="x_ref" valueReference="1100" description="Command-filtered reference for the {altitude z, roll angle φ, pitch angle θ, yaw angle ψ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}: the x_r the inner loop tracks (element units: m, rad, rad, rad, m/s, rad/s, rad/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="8"/>
    </Float64>
    <Int32 name="controller" valueReference="2000" description="Controller: 0 proposed (observer design B, partitioned), 1 proposed-augmented (observer design A), 2 ftc1, 3 ftc2, 4 nominal" causality="parameter" variability="fixed" min="0" max="4" initial="exact" start="0"/>
    <String name="gains_file" valueReference="2100" description="Gains file (TOML, SPEC §5), a path or a file: URI; empty = the FMU&apos;s resources/gains.toml (falling back to the same gains compiled into the binary when the resources cannot be read)" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <Boolean name="allow_gains_mismatch" valueReference="2200" description="Accept a gains file made for other plant parameters (its plant hash differs); logged as uncertified" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="use_builtin_reference" valueReference="2300" description="Track the SPEC §8 reference trajectory instead of the ref inputs, so the FMU runs with nothing connected to ref" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="smc_enabled" valueReference="2400" description="Apply the sliding-mode term u_n of the proposed law (off: measure what it contributes)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="envelope_angle_max" valueReference="2500" description="Largest |φ| and |θ| of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" unit="rad" initial="calculated"/>
    <Float64 name="envelope_rate_max" valueReference="2501" description="Largest |p|, |q|, |r| of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" unit="rad/s" initial="calculated"/>
    <Float64 name="envelope_thrust_ratio_min" valueReference="2502" description="Smallest τz / (m g) of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="envelope_thrust_ratio_max" valueReference="2503" description="Largest τz / (m g) of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="envelope_safety_factor" valueReference="2504" description="Factor the gains file applied to the sampled Jacobian bound" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <String name="gains_source" valueReference="2600" description="Where the gains in use came from: gains_file, resources (the FMU&apos;s resources/gains.toml) or compiled (the same file compiled into the binary, used when the resources cannot be read)" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="m" valueReference="3000" description="Mass, as the plant&apos;s (must be &gt; 0)" causality="parameter" variability="fixed" unit="kg" min="0" initial="exact" start="1.64"/>
    <Float64 name="g" valueReference="3100" description="Gravitational acceleration, as the plant&apos;s" causality="parameter" variability="fixed" unit="m/s2" min="0" initial="exact" start="9.81"/>
    <Float64 name="Ixx" valueReference="3200" description="Roll moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.044" initial="exact" start="0.044"/>
    <Float64 name="Iyy" valueReference="3300" description="Pitch moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.044" initial="exact" start="0.044"/>
    <Float64 name="Izz" valueReference="3400" description="Yaw moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.088" initial="exact" start="0.088"/>
    <Float64 name="Jr" valueReference="3500" description="Rotor moment of inertia (the gyroscopic term M_p ζ), as the plant&apos;s" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.00009" initial="exact" start="0.00009"/>
    <Float64 name="b" valueReference="3600" description="Thrust coefficient, as the plant&apos;s" causality="parameter" variability="fixed" unit="N.s2" min="0" nominal="0.00001" initial="exact" start="0.00001"/>
    <Float64 name="d" valueReference="3700" description="Drag coefficient, as the plant&apos;s" causality="parameter" variability="fixed" unit="N.m.s2" min="0" nominal="3e-7" initial="exact" start="3e-7"/>
    <Float64 name="l" valueReference="3800" description="Arm length, as the plant&apos;s" causality="parameter" variability="fixed" unit="m" min="0" initial="exact" start="0.4"/>
    <Float64 name="Omega_max" valueReference="3900" description="Largest rotor speed: the allocation clamps to [0, Omega_max]" causality="parameter" variability="fixed" unit="rad/s" min="0" nominal="800" initial="exact" start="800"/>
    <Int32 name="geometry" valueReference="4100" description="Rotor map of the allocation: 0 = B_Ω as printed in (49), 1 = the true 45° star, 2 = coaxial X8" causality="parameter" variability="fixed" min="0" max="2" initial="exact" start="0"/>
    <Float64 name="gamma_scale" valueReference="5000" description="Multiplies the gains file&apos;s Γ (1 = as designed; otherwise logged as uncertified)" causality="parameter" variability="fixed" min="0" initial="exact" start="1"/>
    <Float64 name="sigma_scale" valueReference="5100" description="Multiplies the gains file&apos;s Σ (1 = as designed; otherwise logged as uncertified)" causality="parameter" variability="fixed" min="0" initial="exact" start="1"/>
    <Float64 name="a_f" valueReference="5200" description="Pole a_f of the output filter A_f = a_f I4 (SPEC §4); the gains are certified only at the gains file&apos;s value" causality="parameter" variability="fixed" unit="1/s" min="0" initial="exact" start="10"/>
    <Float64 name="eta_s" valueReference="5300" description="Reaching margin η_s of the sliding gain ρ (34)" causality="parameter" variability="fixed" min="0" initial="exact" start="0.3"/>
    <Float64 name="rho_p" valueReference="5400" description="Boundary-layer width ρ_p of u_n = −ρ δ / (‖δ‖ + ρ_p), (43) (must be &gt; 0)" causality="parameter" variability="fixed" min="0" initial="exact" start="0.05"/>
    <Float64 name="k_rho" valueReference="5500" description="Adaptation rate k_ρ of ρ̄ (34)" causality="parameter" variability="fixed" min="0" initial="exact" start="0.5"/>
    <Float64 name="rho_bar_max" valueReference="5600" description="Cap on ρ̄ (D15)" causality="parameter" variability="fixed" min="0" initial="exact" start="20"/>
    <Float64 name="kp" valueReference="5700" description="Outer-loop PID proportional gain on x and y (SPEC §6)" causality="parameter" variability="fixed" unit="1/s2" min="0" initial="exact" start="1.2"/>
    <Float64 name="kd" valueReference="5800" description="Outer-loop PID derivative gain on x and y" causality="parameter" variability="fixed" unit="1/s" min="0" initial="exact" start="1.8"/>
    <Float64 name="ki" valueReference="5900" description="Outer-loop PID integral gain on x and y" causality="parameter" variability="fixed" unit="1/s3" min="0" initial="exact" start="0.15"/>
    <Float64 name="attitude_limit" valueReference="6000" description="Largest outer-loop attitude command |φ_r|, |θ_r| (must be &gt; 0)" causality="parameter" variability="fixed" unit="rad" min="0" initial="exact" start="0.35"/>
    <Float64 name="uc_tau" valueReference="6100" description="Time constant of the first-order low-pass on u_c = −f̂_a; 0 = off (SPEC §4)" causality="parameter" variability="fixed" unit="s" min="0" initial="exact" start="0"/>
    <Float64 name="filter_omega" valueReference="6200" description="Natural frequency of the second-order command filter on every reference (SPEC §6)" causality="parameter" variability="fixed" unit="rad/s" min="0" initial="exact" start="15"/>
    <Float64 name="filter_zeta" valueReference="6300" description="Damping ratio of the command filter (must be &gt; 0)" causality="parameter" variability="fixed" min="0" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="400" dependencies=""/>
    <Output valueReference="500" dependencies=""/>
    <Output valueReference="600" dependencies=""/>
    <Output valueReference="700" dependencies=""/>
    <Output valueReference="800" dependencies=""/>
    <Output valueReference="900" dependencies=""/>
    <Output valueReference="1000" dependencies=""/>
    <Output valueReference="1100" dependencies=""/>
    <InitialUnknown valueReference="300" dependencies="3000 3100 3600"/>
    <InitialUnknown valueReference="400" dependencies=""/>
    <InitialUnknown valueReference="500" dependencies=""/>
    <InitialUnknown valueReference="600" dependencies=""/>
    <InitialUnknown valueReference="700" dependencies=""/>
    <InitialUnknown valueReference="800" dependencies=""/>
    <InitialUnknown valueReference="900" dependencies=""/>
    <InitialUnknown valueReference="1000" dependencies=""/>
    <InitialUnknown valueReference="1100" dependencies=""/>
    <InitialUnknown valueReference="2500" dependencies="2100"/>
    <InitialUnknown valueReference="2501" dependencies="2100"/>
    <InitialUnknown valueReference="2502" dependencies="2100"/>
    <InitialUnknown valueReference="2503" dependencies="2100"/>
    <InitialUnknown valueReference="2504" dependencies="2100"/>
    <InitialUnknown valueReference="2600" dependencies="2100"/>
  </ModelStructure>
</fmiModelDescription>
