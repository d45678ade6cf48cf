<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="OctorotorPlant" instantiationToken="{dbbcfb90-2f7b-19f5-df22-0a04c9d51e2d}" description="Octorotor of (44)-(49) with actuator, rotor and sensor faults, noise, wind and gusts (SPEC §2): rotor speeds in, measurements and the true signals out" author="octoftc" version="0.1.0" generationTool="octoftc fmi-core 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="octorotor_plant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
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
    <Float64 name="Omega" valueReference="100" description="Commanded speed of rotor {1, 2, 3, 4, 5, 6, 7, 8}, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous" unit="rad/s" min="0" nominal="450" start="448.447321321022 448.447321321022 448.447321321022 448.447321321022 448.447321321022 448.447321321022 448.447321321022 448.447321321022">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="y" valueReference="200" description="Measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}: true state + sensor fault + noise (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="x_true" valueReference="300" description="True {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r} (Euler-angle rates equal body rates, as in (44)) (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="fa_true" valueReference="400" description="True actuator fault on {u_z = τz/m − g, the roll torque τφ, the pitch torque τθ, the yaw torque τψ}: u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2) (element units: m/s2, N.m, N.m, N.m)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fs_true" valueReference="500" description="True sensor fault on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}: bias + sine + drift, without the noise (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="Omega_actual" valueReference="600" description="Actual speed of rotor {1, 2, 3, 4, 5, 6, 7, 8} (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" unit="rad/s" min="0" nominal="450" initial="calculated">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="Omega_d" valueReference="700" description="Residual rotor speed Ω_d = −Ω1 − Ω2 + Ω3 + Ω4 − Ω5 − Ω6 + Ω7 + Ω8 of (45), of the actual speeds" causality="output" variability="continuous" unit="rad/s" initial="calculated"/>
    <Float64 name="m" valueReference="1000" description="Mass (must be &gt; 0)" causality="parameter" variability="fixed" unit="kg" min="0" initial="exact" start="1.64"/>
    <Float64 name="g" valueReference="1100" description="Gravitational acceleration (must be &gt; 0)" causality="parameter" variability="fixed" unit="m/s2" min="0" initial="exact" start="9.81"/>
    <Float64 name="Ixx" valueReference="1200" description="Roll moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.044" initial="exact" start="0.044"/>
    <Float64 name="Iyy" valueReference="1300" description="Pitch moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.044" initial="exact" start="0.044"/>
    <Float64 name="Izz" valueReference="1400" description="Yaw moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.088" initial="exact" start="0.088"/>
    <Float64 name="Jr" valueReference="1500" description="Rotor moment of inertia of the gyroscopic term; 0 switches it off" causality="parameter" variability="fixed" unit="kg.m2" min="0" nominal="0.00009" initial="exact" start="0.00009"/>
    <Float64 name="b" valueReference="1600" description="Thrust coefficient: a rotor&apos;s thrust is b Ω² (must be &gt; 0)" causality="parameter" variability="fixed" unit="N.s2" min="0" nominal="0.00001" initial="exact" start="0.00001"/>
    <Float64 name="d" valueReference="1700" description="Drag coefficient: a rotor&apos;s yaw torque is d Ω² (must be &gt; 0)" causality="parameter" variability="fixed" unit="N.m.s2" min="0" nominal="3e-7" initial="exact" start="3e-7"/>
    <Float64 name="l" valueReference="1800" description="Arm length (must be &gt; 0)" causality="parameter" variability="fixed" unit="m" min="0" initial="exact" start="0.4"/>
    <Float64 name="Omega_max" valueReference="1900" description="Largest rotor speed; commands are clamped to [0, Omega_max]; must exceed the hover speed √(m g / (8 b))" causality="parameter" variability="fixed" unit="rad/s" min="0" nominal="800" initial="exact" start="800"/>
    <Float64 name="tau_motor" valueReference="2000" description="Time constant of the first-order motor lag; 0 = ideal motor, as in the paper" causality="parameter" variability="fixed" unit="s" min="0" initial="exact" start="0"/>
    <Int32 name="geometry" valueReference="2100" description="Rotor map: 0 = B_Ω exactly as printed in (49) (default), 1 = the true 45° star, 2 = coaxial X8 (four arms, upper and lower rotor of opposite spin)" causality="parameter" variability="fixed" min="0" max="2" initial="exact" start="0"/>
    <Float64 name="x0" valueReference="2200" description="Initial {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r} (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="parameter" variability="fixed" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="loe" valueReference="3000" description="Virtual-channel loss of effectiveness w on {u_z = τz/m − g, the roll torque τφ, the pitch torque τθ, the yaw torque τψ}: u_p,eff = (1 − w) u_p from loe_t0[i] (the paper&apos;s w_p; SPEC §2)" causality="parameter" variability="fixed" min="0" max="1" initial="exact" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="loe_t0" valueReference="3100" description="Onset time of loe[i], the loss on {u_z = τz/m − g, the roll torque τφ, the pitch torque τθ, the yaw torque τψ}" causality="parameter" variability="fixed" unit="s" initial="exact" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="rotor_loe" valueReference="3200" description="Loss of effectiveness λ of rotor {1, 2, 3, 4, 5, 6, 7, 8}: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" min="0" max="1" initial="exact" start="0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="rotor_loe_t0" valueReference="3300" description="Onset time of the loss of rotor {1, 2, 3, 4, 5, 6, 7, 8}" causality="parameter" variability="fixed" unit="s" initial="exact" start="0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="sensor_bias" valueReference="3400" description="Constant bias on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}, from sensor_t0[i] (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="parameter" variability="fixed" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="sensor_sine_amp" valueReference="3500" description="Amplitude a of the sine fault a sin(2π f t) on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}, from sensor_t0[i] (t is absolute time, as in (55)) (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="parameter" variability="fixed" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="sensor_sine_freq" valueReference="3600" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}" causality="parameter" variability="fixed" unit="Hz" min="0" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="sensor_drift" valueReference="3700" description="Drift rate (channel unit per second) of the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}, counted from sensor_t0[i] (element units: m/s, m/s, m/s, rad/s, rad/s, rad/s, m/s2, m/s2, m/s2, rad/s2, rad/s2, rad/s2)" causality="parameter" variability="fixed" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="sensor_t0" valueReference="3800" description="Onset time of the bias, sine and drift faults on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r}" causality="parameter" variability="fixed" unit="s" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="noise_std" valueReference="3900" description="Standard deviation of the white noise on the measured {x position, y position, altitude z, roll angle φ, pitch angle θ, yaw angle ψ, velocity ẋ, velocity ẏ, vertical velocity ż, roll rate p, pitch rate q, yaw rate r} (seeded by noise_seed; a pure function of the seed and the sample index) (element units: m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s)" causality="parameter" variability="fixed" min="0" initial="exact" start="0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="12"/>
    </Float64>
    <Int32 name="noise_seed" valueReference="4000" description="Seed of the measurement noise and of the gusts (two independent streams)" causality="parameter" variability="fixed" min="0" max="2147483647" initial="exact" start="1"/>
    <Float64 name="wind" valueReference="4100" description="Constant wind force along the world {x, y, z} axis" causality="parameter" variability="fixed" unit="N" initial="exact" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gust_std" valueReference="4200" description="Standard deviation of the first-order (Dryden-like) gust force along the world {x, y, z} axis" causality="parameter" variability="fixed" unit="N" min="0" initial="exact" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gust_tau" valueReference="4300" description="Correlation time of the gusts (must be &gt; 0)" causality="parameter" variability="fixed" unit="s" min="0" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200" dependencies=""/>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="400" dependencies=""/>
    <Output valueReference="500" dependencies=""/>
    <Output valueReference="600" dependencies=""/>
    <Output valueReference="700" dependencies=""/>
    <InitialUnknown valueReference="200" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
    <InitialUnknown valueReference="300" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
    <InitialUnknown valueReference="400" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
    <InitialUnknown valueReference="500" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
    <InitialUnknown valueReference="600" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
    <InitialUnknown valueReference="700" dependencies="0 100 1000 1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 2100 2200 3000 3100 3200 3300 3400 3500 3600 3700 3800 3900 4000 4100 4200 4300"/>
  </ModelStructure>
</fmiModelDescription>
