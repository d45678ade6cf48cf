<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OctorotorFtc" guid="{d5c56501-2977-c78f-67da-4198c665b379}" description="Fault-tolerant octorotor controller (SPEC §4-§7): outer-loop PID, fault-estimation observer, linear feedback, fault compensation, adaptive integral sliding mode and control allocation; also FTC-I, FTC-II and a nominal controller" author="octoftc" version="0.1.0" generationTool="octoftc fmi-core 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="octorotor_ftc" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always sent when a logger exists)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always sent when a logger exists)"/>
    <Category name="logCalls" description="A trace line for every FMI function call"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="25" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y[1]" valueReference="100" description="Measured x position (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="y[2]" valueReference="101" description="Measured y position (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="y[3]" valueReference="102" description="Measured altitude z (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="y[4]" valueReference="103" description="Measured roll angle φ (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="y[5]" valueReference="104" description="Measured pitch angle θ (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="y[6]" valueReference="105" description="Measured yaw angle ψ (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y[7]" valueReference="106" description="Measured velocity ẋ (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="y[8]" valueReference="107" description="Measured velocity ẏ (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="y[9]" valueReference="108" description="Measured vertical velocity ż (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y[10]" valueReference="109" description="Measured roll rate p (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="y[11]" valueReference="110" description="Measured pitch rate q (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="y[12]" valueReference="111" description="Measured yaw rate r (connect the plant&apos;s y[i]); held over the step" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="ref[1]" valueReference="200" description="Reference x position (used only when use_builtin_reference = false)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="ref[2]" valueReference="201" description="Reference y position (used only when use_builtin_reference = false)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="ref[3]" valueReference="202" description="Reference altitude z (used only when use_builtin_reference = false)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="ref[4]" valueReference="203" description="Reference yaw angle ψ (used only when use_builtin_reference = false)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="Omega_cmd[1]" valueReference="300" description="Commanded speed of rotor 1: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="Omega_cmd[2]" valueReference="301" description="Commanded speed of rotor 2: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="Omega_cmd[3]" valueReference="302" description="Commanded speed of rotor 3: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="Omega_cmd[4]" valueReference="303" description="Commanded speed of rotor 4: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="Omega_cmd[5]" valueReference="304" description="Commanded speed of rotor 5: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="Omega_cmd[6]" valueReference="305" description="Commanded speed of rotor 6: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="Omega_cmd[7]" valueReference="306" description="Commanded speed of rotor 7: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="Omega_cmd[8]" valueReference="307" description="Commanded speed of rotor 8: the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="u[1]" valueReference="400" description="Commanded u_z = τz/m − g of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="u[2]" valueReference="401" description="Commanded the roll torque τφ of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="u[3]" valueReference="402" description="Commanded the pitch torque τθ of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="u[4]" valueReference="403" description="Commanded the yaw torque τψ of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="fa_hat[1]" valueReference="500" description="Estimated actuator fault on u_z = τz/m − g (0 for ftc1 and nominal, which have no estimator)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="fa_hat[2]" valueReference="501" description="Estimated actuator fault on the roll torque τφ (0 for ftc1 and nominal, which have no estimator)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="fa_hat[3]" valueReference="502" description="Estimated actuator fault on the pitch torque τθ (0 for ftc1 and nominal, which have no estimator)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="fa_hat[4]" valueReference="503" description="Estimated actuator fault on the yaw torque τψ (0 for ftc1 and nominal, which have no estimator)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="fs_hat[1]" valueReference="600" description="Estimated sensor fault on the measured z (the position and angle sensors; the rate sensors are taken as healthy, D4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="fs_hat[2]" valueReference="601" description="Estimated sensor fault on the measured φ (the position and angle sensors; the rate sensors are taken as healthy, D4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="fs_hat[3]" valueReference="602" description="Estimated sensor fault on the measured θ (the position and angle sensors; the rate sensors are taken as healthy, D4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="fs_hat[4]" valueReference="603" description="Estimated sensor fault on the measured ψ (the position and angle sensors; the rate sensors are taken as healthy, D4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="x_hat[1]" valueReference="700" description="Estimated altitude z of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="x_hat[2]" valueReference="701" description="Estimated roll angle φ of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="x_hat[3]" valueReference="702" description="Estimated pitch angle θ of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="x_hat[4]" valueReference="703" description="Estimated yaw angle ψ of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="x_hat[5]" valueReference="704" description="Estimated vertical velocity ż of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="x_hat[6]" valueReference="705" description="Estimated roll rate p of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="x_hat[7]" valueReference="706" description="Estimated pitch rate q of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="x_hat[8]" valueReference="707" description="Estimated yaw rate r of x_p (the raw measurement for ftc1 and nominal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="delta[1]" valueReference="800" description="Sliding variable δ of (32) on channel z (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel&apos;s rate unit)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="delta[2]" valueReference="801" description="Sliding variable δ of (32) on channel φ (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel&apos;s rate unit)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="delta[3]" valueReference="802" description="Sliding variable δ of (32) on channel θ (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel&apos;s rate unit)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="delta[4]" valueReference="803" description="Sliding variable δ of (32) on channel ψ (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel&apos;s rate unit)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="rho_bar" valueReference="900" description="Adaptive sliding gain ρ̄ of (34), with a dead-zone and a cap (D15)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="att_cmd[1]" valueReference="1000" description="Outer-loop roll φ_r command of the PID on x and y, clamped to ±attitude_limit, before the command filter" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="att_cmd[2]" valueReference="1001" description="Outer-loop pitch θ_r command of the PID on x and y, clamped to ±attitude_limit, before the command filter" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="x_ref[1]" valueReference="1100" description="Command-filtered reference for the altitude z: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="x_ref[2]" valueReference="1101" description="Command-filtered reference for the roll angle φ: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="x_ref[3]" valueReference="1102" description="Command-filtered reference for the pitch angle θ: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="x_ref[4]" valueReference="1103" description="Command-filtered reference for the yaw angle ψ: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="x_ref[5]" valueReference="1104" description="Command-filtered reference for the vertical velocity ż: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="x_ref[6]" valueReference="1105" description="Command-filtered reference for the roll rate p: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="x_ref[7]" valueReference="1106" description="Command-filtered reference for the pitch rate q: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="x_ref[8]" valueReference="1107" description="Command-filtered reference for the yaw rate r: the x_r the inner loop tracks" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="controller" valueReference="2000" description="Controller: 0 proposed (observer design B, partitioned), 1 proposed-augmented (observer design A), 2 ftc1, 3 ftc2, 4 nominal" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="4" start="0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="gains_file" valueReference="2100" description="Gains file (TOML, SPEC §5), a path or a file: URI; empty = the FMU&apos;s resources/gains.toml (falling back to the same gains compiled into the binary when the resources cannot be read)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="allow_gains_mismatch" valueReference="2200" description="Accept a gains file made for other plant parameters (its plant hash differs); logged as uncertified" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="use_builtin_reference" valueReference="2300" description="Track the SPEC §8 reference trajectory instead of the ref inputs, so the FMU runs with nothing connected to ref" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="smc_enabled" valueReference="2400" description="Apply the sliding-mode term u_n of the proposed law (off: measure what it contributes)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="envelope_angle_max" valueReference="2500" description="Largest |φ| and |θ| of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="envelope_rate_max" valueReference="2501" description="Largest |p|, |q|, |r| of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="envelope_thrust_ratio_min" valueReference="2502" description="Smallest τz / (m g) of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="envelope_thrust_ratio_max" valueReference="2503" description="Largest τz / (m g) of the gains file&apos;s Lipschitz envelope" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="envelope_safety_factor" valueReference="2504" description="Factor the gains file applied to the sampled Jacobian bound" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="gains_source" valueReference="2600" description="Where the gains in use came from: gains_file, resources (the FMU&apos;s resources/gains.toml) or compiled (the same file compiled into the binary, used when the resources cannot be read)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <String/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="m" valueReference="3000" description="Mass, as the plant&apos;s (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="1.64"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="g" valueReference="3100" description="Gravitational acceleration, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="Ixx" valueReference="3200" description="Roll moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.044" start="0.044"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="Iyy" valueReference="3300" description="Pitch moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.044" start="0.044"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="Izz" valueReference="3400" description="Yaw moment of inertia, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.088" start="0.088"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="Jr" valueReference="3500" description="Rotor moment of inertia (the gyroscopic term M_p ζ), as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.00009" start="0.00009"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="b" valueReference="3600" description="Thrust coefficient, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2" min="0" nominal="0.00001" start="0.00001"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="d" valueReference="3700" description="Drag coefficient, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2" min="0" nominal="3e-7" start="3e-7"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="l" valueReference="3800" description="Arm length, as the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="Omega_max" valueReference="3900" description="Largest rotor speed: the allocation clamps to [0, Omega_max]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" nominal="800" start="800"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="geometry" valueReference="4100" description="Rotor map of the allocation: 0 = B_Ω as printed in (49), 1 = the true 45° star, 2 = coaxial X8" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="gamma_scale" valueReference="5000" description="Multiplies the gains file&apos;s Γ (1 = as designed; otherwise logged as uncertified)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="sigma_scale" valueReference="5100" description="Multiplies the gains file&apos;s Σ (1 = as designed; otherwise logged as uncertified)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="a_f" valueReference="5200" description="Pole a_f of the output filter A_f = a_f I4 (SPEC §4); the gains are certified only at the gains file&apos;s value" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="eta_s" valueReference="5300" description="Reaching margin η_s of the sliding gain ρ (34)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="rho_p" valueReference="5400" description="Boundary-layer width ρ_p of u_n = −ρ δ / (‖δ‖ + ρ_p), (43) (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="k_rho" valueReference="5500" description="Adaptation rate k_ρ of ρ̄ (34)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="rho_bar_max" valueReference="5600" description="Cap on ρ̄ (D15)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="20"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="kp" valueReference="5700" description="Outer-loop PID proportional gain on x and y (SPEC §6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1.2"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="kd" valueReference="5800" description="Outer-loop PID derivative gain on x and y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="1.8"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="ki" valueReference="5900" description="Outer-loop PID integral gain on x and y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" min="0" start="0.15"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="attitude_limit" valueReference="6000" description="Largest outer-loop attitude command |φ_r|, |θ_r| (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="uc_tau" valueReference="6100" description="Time constant of the first-order low-pass on u_c = −f̂_a; 0 = off (SPEC §4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="filter_omega" valueReference="6200" description="Natural frequency of the second-order command filter on every reference (SPEC §6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="15"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="filter_zeta" valueReference="6300" description="Damping ratio of the command filter (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="18" dependencies="72 73 78"/>
      <Unknown index="19" dependencies="72 73 78"/>
      <Unknown index="20" dependencies="72 73 78"/>
      <Unknown index="21" dependencies="72 73 78"/>
      <Unknown index="22" dependencies="72 73 78"/>
      <Unknown index="23" dependencies="72 73 78"/>
      <Unknown index="24" dependencies="72 73 78"/>
      <Unknown index="25" dependencies="72 73 78"/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="66" dependencies="62"/>
      <Unknown index="67" dependencies="62"/>
      <Unknown index="68" dependencies="62"/>
      <Unknown index="69" dependencies="62"/>
      <Unknown index="70" dependencies="62"/>
      <Unknown index="71" dependencies="62"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
