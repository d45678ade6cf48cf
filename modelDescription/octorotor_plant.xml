<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OctorotorPlant" guid="{dbbcfb90-2f7b-19f5-df22-0a04c9d51e2d}" description="Octorotor of (44)-(49) with actuator, rotor and sensor faults, noise, wind and gusts (SPEC §2): rotor speeds in, measurements and the true signals out" author="octoftc" version="0.1.0" generationTool="octoftc fmi-core 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="octorotor_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="Omega[1]" valueReference="100" description="Commanded speed of rotor 1, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="Omega[2]" valueReference="101" description="Commanded speed of rotor 2, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="Omega[3]" valueReference="102" description="Commanded speed of rotor 3, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="Omega[4]" valueReference="103" description="Commanded speed of rotor 4, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Omega[5]" valueReference="104" description="Commanded speed of rotor 5, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Omega[6]" valueReference="105" description="Commanded speed of rotor 6, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Omega[7]" valueReference="106" description="Commanded speed of rotor 7, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="Omega[8]" valueReference="107" description="Commanded speed of rotor 8, held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0" nominal="450" start="448.447321321022"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="y[1]" valueReference="200" description="Measured x position: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y[2]" valueReference="201" description="Measured y position: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="y[3]" valueReference="202" description="Measured altitude z: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="y[4]" valueReference="203" description="Measured roll angle φ: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="y[5]" valueReference="204" description="Measured pitch angle θ: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="y[6]" valueReference="205" description="Measured yaw angle ψ: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="y[7]" valueReference="206" description="Measured velocity ẋ: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="y[8]" valueReference="207" description="Measured velocity ẏ: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="y[9]" valueReference="208" description="Measured vertical velocity ż: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="y[10]" valueReference="209" description="Measured roll rate p: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="y[11]" valueReference="210" description="Measured pitch rate q: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="y[12]" valueReference="211" description="Measured yaw rate r: true state + sensor fault + noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="x_true[1]" valueReference="300" description="True x position (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="x_true[2]" valueReference="301" description="True y position (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="x_true[3]" valueReference="302" description="True altitude z (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="x_true[4]" valueReference="303" description="True roll angle φ (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="x_true[5]" valueReference="304" description="True pitch angle θ (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="x_true[6]" valueReference="305" description="True yaw angle ψ (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="x_true[7]" valueReference="306" description="True velocity ẋ (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="x_true[8]" valueReference="307" description="True velocity ẏ (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="x_true[9]" valueReference="308" description="True vertical velocity ż (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="x_true[10]" valueReference="309" description="True roll rate p (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="x_true[11]" valueReference="310" description="True pitch rate q (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="x_true[12]" valueReference="311" description="True yaw rate r (Euler-angle rates equal body rates, as in (44))" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="fa_true[1]" valueReference="400" description="True actuator fault on u_z = τz/m − g: u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="fa_true[2]" valueReference="401" description="True actuator fault on the roll torque τφ: u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="fa_true[3]" valueReference="402" description="True actuator fault on the pitch torque τθ: u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="fa_true[4]" valueReference="403" description="True actuator fault on the yaw torque τψ: u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="fs_true[1]" valueReference="500" description="True sensor fault on the measured x position: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="fs_true[2]" valueReference="501" description="True sensor fault on the measured y position: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="fs_true[3]" valueReference="502" description="True sensor fault on the measured altitude z: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="fs_true[4]" valueReference="503" description="True sensor fault on the measured roll angle φ: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="fs_true[5]" valueReference="504" description="True sensor fault on the measured pitch angle θ: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="fs_true[6]" valueReference="505" description="True sensor fault on the measured yaw angle ψ: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="fs_true[7]" valueReference="506" description="True sensor fault on the measured velocity ẋ: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="fs_true[8]" valueReference="507" description="True sensor fault on the measured velocity ẏ: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="fs_true[9]" valueReference="508" description="True sensor fault on the measured vertical velocity ż: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="fs_true[10]" valueReference="509" description="True sensor fault on the measured roll rate p: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="fs_true[11]" valueReference="510" description="True sensor fault on the measured pitch rate q: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="fs_true[12]" valueReference="511" description="True sensor fault on the measured yaw rate r: bias + sine + drift, without the noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="Omega_actual[1]" valueReference="600" description="Actual speed of rotor 1 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="Omega_actual[2]" valueReference="601" description="Actual speed of rotor 2 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="Omega_actual[3]" valueReference="602" description="Actual speed of rotor 3 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Omega_actual[4]" valueReference="603" description="Actual speed of rotor 4 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="Omega_actual[5]" valueReference="604" description="Actual speed of rotor 5 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="Omega_actual[6]" valueReference="605" description="Actual speed of rotor 6 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="Omega_actual[7]" valueReference="606" description="Actual speed of rotor 7 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Omega_actual[8]" valueReference="607" description="Actual speed of rotor 8 (the clamped command, through the motor lag when tau_motor &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" min="0" nominal="450"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Omega_d" valueReference="700" description="Residual rotor speed Ω_d = −Ω1 − Ω2 + Ω3 + Ω4 − Ω5 − Ω6 + Ω7 + Ω8 of (45), of the actual speeds" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="m" valueReference="1000" description="Mass (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="1.64"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="g" valueReference="1100" description="Gravitational acceleration (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="Ixx" valueReference="1200" description="Roll moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.044" start="0.044"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="Iyy" valueReference="1300" description="Pitch moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.044" start="0.044"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="Izz" valueReference="1400" description="Yaw moment of inertia (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.088" start="0.088"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="Jr" valueReference="1500" description="Rotor moment of inertia of the gyroscopic term; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" nominal="0.00009" start="0.00009"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="b" valueReference="1600" description="Thrust coefficient: a rotor&apos;s thrust is b Ω² (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2" min="0" nominal="0.00001" start="0.00001"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="d" valueReference="1700" description="Drag coefficient: a rotor&apos;s yaw torque is d Ω² (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2" min="0" nominal="3e-7" start="3e-7"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="l" valueReference="1800" description="Arm length (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="Omega_max" valueReference="1900" description="Largest rotor speed; commands are clamped to [0, Omega_max]; must exceed the hover speed √(m g / (8 b))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" nominal="800" start="800"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="tau_motor" valueReference="2000" description="Time constant of the first-order motor lag; 0 = ideal motor, as in the paper" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="geometry" valueReference="2100" description="Rotor map: 0 = B_Ω exactly as printed in (49) (default), 1 = the true 45° star, 2 = coaxial X8 (four arms, upper and lower rotor of opposite spin)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="x0[1]" valueReference="2200" description="Initial x position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="x0[2]" valueReference="2201" description="Initial y position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="x0[3]" valueReference="2202" description="Initial altitude z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="x0[4]" valueReference="2203" description="Initial roll angle φ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="x0[5]" valueReference="2204" description="Initial pitch angle θ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="x0[6]" valueReference="2205" description="Initial yaw angle ψ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="x0[7]" valueReference="2206" description="Initial velocity ẋ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="x0[8]" valueReference="2207" description="Initial velocity ẏ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="x0[9]" valueReference="2208" description="Initial vertical velocity ż" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="x0[10]" valueReference="2209" description="Initial roll rate p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="x0[11]" valueReference="2210" description="Initial pitch rate q" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="x0[12]" valueReference="2211" description="Initial yaw rate r" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="loe[1]" valueReference="3000" description="Virtual-channel loss of effectiveness w on u_z = τz/m − g: u_p,eff = (1 − w) u_p from loe_t0[i] (the paper&apos;s w_p; SPEC §2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="loe[2]" valueReference="3001" description="Virtual-channel loss of effectiveness w on the roll torque τφ: u_p,eff = (1 − w) u_p from loe_t0[i] (the paper&apos;s w_p; SPEC §2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="loe[3]" valueReference="3002" description="Virtual-channel loss of effectiveness w on the pitch torque τθ: u_p,eff = (1 − w) u_p from loe_t0[i] (the paper&apos;s w_p; SPEC §2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="loe[4]" valueReference="3003" description="Virtual-channel loss of effectiveness w on the yaw torque τψ: u_p,eff = (1 − w) u_p from loe_t0[i] (the paper&apos;s w_p; SPEC §2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="loe_t0[1]" valueReference="3100" description="Onset time of loe[i], the loss on u_z = τz/m − g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="loe_t0[2]" valueReference="3101" description="Onset time of loe[i], the loss on the roll torque τφ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="loe_t0[3]" valueReference="3102" description="Onset time of loe[i], the loss on the pitch torque τθ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="loe_t0[4]" valueReference="3103" description="Onset time of loe[i], the loss on the yaw torque τψ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="rotor_loe[1]" valueReference="3200" description="Loss of effectiveness λ of rotor 1: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="rotor_loe[2]" valueReference="3201" description="Loss of effectiveness λ of rotor 2: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="rotor_loe[3]" valueReference="3202" description="Loss of effectiveness λ of rotor 3: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="rotor_loe[4]" valueReference="3203" description="Loss of effectiveness λ of rotor 4: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="rotor_loe[5]" valueReference="3204" description="Loss of effectiveness λ of rotor 5: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="rotor_loe[6]" valueReference="3205" description="Loss of effectiveness λ of rotor 6: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="rotor_loe[7]" valueReference="3206" description="Loss of effectiveness λ of rotor 7: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="rotor_loe[8]" valueReference="3207" description="Loss of effectiveness λ of rotor 8: its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="rotor_loe_t0[1]" valueReference="3300" description="Onset time of the loss of rotor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="rotor_loe_t0[2]" valueReference="3301" description="Onset time of the loss of rotor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="rotor_loe_t0[3]" valueReference="3302" description="Onset time of the loss of rotor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="rotor_loe_t0[4]" valueReference="3303" description="Onset time of the loss of rotor 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="rotor_loe_t0[5]" valueReference="3304" description="Onset time of the loss of rotor 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="rotor_loe_t0[6]" valueReference="3305" description="Onset time of the loss of rotor 6" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="rotor_loe_t0[7]" valueReference="3306" description="Onset time of the loss of rotor 7" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="rotor_loe_t0[8]" valueReference="3307" description="Onset time of the loss of rotor 8" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="sensor_bias[1]" valueReference="3400" description="Constant bias on the measured x position, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="sensor_bias[2]" valueReference="3401" description="Constant bias on the measured y position, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="sensor_bias[3]" valueReference="3402" description="Constant bias on the measured altitude z, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="sensor_bias[4]" valueReference="3403" description="Constant bias on the measured roll angle φ, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="sensor_bias[5]" valueReference="3404" description="Constant bias on the measured pitch angle θ, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="sensor_bias[6]" valueReference="3405" description="Constant bias on the measured yaw angle ψ, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="sensor_bias[7]" valueReference="3406" description="Constant bias on the measured velocity ẋ, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="sensor_bias[8]" valueReference="3407" description="Constant bias on the measured velocity ẏ, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="sensor_bias[9]" valueReference="3408" description="Constant bias on the measured vertical velocity ż, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="sensor_bias[10]" valueReference="3409" description="Constant bias on the measured roll rate p, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="sensor_bias[11]" valueReference="3410" description="Constant bias on the measured pitch rate q, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="sensor_bias[12]" valueReference="3411" description="Constant bias on the measured yaw rate r, from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="sensor_sine_amp[1]" valueReference="3500" description="Amplitude a of the sine fault a sin(2π f t) on the measured x position, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="sensor_sine_amp[2]" valueReference="3501" description="Amplitude a of the sine fault a sin(2π f t) on the measured y position, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="sensor_sine_amp[3]" valueReference="3502" description="Amplitude a of the sine fault a sin(2π f t) on the measured altitude z, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="sensor_sine_amp[4]" valueReference="3503" description="Amplitude a of the sine fault a sin(2π f t) on the measured roll angle φ, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="sensor_sine_amp[5]" valueReference="3504" description="Amplitude a of the sine fault a sin(2π f t) on the measured pitch angle θ, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="sensor_sine_amp[6]" valueReference="3505" description="Amplitude a of the sine fault a sin(2π f t) on the measured yaw angle ψ, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="sensor_sine_amp[7]" valueReference="3506" description="Amplitude a of the sine fault a sin(2π f t) on the measured velocity ẋ, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="sensor_sine_amp[8]" valueReference="3507" description="Amplitude a of the sine fault a sin(2π f t) on the measured velocity ẏ, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="sensor_sine_amp[9]" valueReference="3508" description="Amplitude a of the sine fault a sin(2π f t) on the measured vertical velocity ż, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="sensor_sine_amp[10]" valueReference="3509" description="Amplitude a of the sine fault a sin(2π f t) on the measured roll rate p, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="sensor_sine_amp[11]" valueReference="3510" description="Amplitude a of the sine fault a sin(2π f t) on the measured pitch rate q, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="sensor_sine_amp[12]" valueReference="3511" description="Amplitude a of the sine fault a sin(2π f t) on the measured yaw rate r, from sensor_t0[i] (t is absolute time, as in (55))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="sensor_sine_freq[1]" valueReference="3600" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured x position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="sensor_sine_freq[2]" valueReference="3601" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured y position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="sensor_sine_freq[3]" valueReference="3602" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured altitude z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="sensor_sine_freq[4]" valueReference="3603" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured roll angle φ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="sensor_sine_freq[5]" valueReference="3604" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured pitch angle θ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="sensor_sine_freq[6]" valueReference="3605" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured yaw angle ψ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="sensor_sine_freq[7]" valueReference="3606" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured velocity ẋ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="sensor_sine_freq[8]" valueReference="3607" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured velocity ẏ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="sensor_sine_freq[9]" valueReference="3608" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured vertical velocity ż" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="sensor_sine_freq[10]" valueReference="3609" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured roll rate p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="sensor_sine_freq[11]" valueReference="3610" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured pitch rate q" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="sensor_sine_freq[12]" valueReference="3611" description="Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured yaw rate r" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="sensor_drift[1]" valueReference="3700" description="Drift rate (channel unit per second) of the measured x position, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="sensor_drift[2]" valueReference="3701" description="Drift rate (channel unit per second) of the measured y position, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="sensor_drift[3]" valueReference="3702" description="Drift rate (channel unit per second) of the measured altitude z, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="sensor_drift[4]" valueReference="3703" description="Drift rate (channel unit per second) of the measured roll angle φ, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="sensor_drift[5]" valueReference="3704" description="Drift rate (channel unit per second) of the measured pitch angle θ, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="sensor_drift[6]" valueReference="3705" description="Drift rate (channel unit per second) of the measured yaw angle ψ, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="sensor_drift[7]" valueReference="3706" description="Drift rate (channel unit per second) of the measured velocity ẋ, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="sensor_drift[8]" valueReference="3707" description="Drift rate (channel unit per second) of the measured velocity ẏ, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="sensor_drift[9]" valueReference="3708" description="Drift rate (channel unit per second) of the measured vertical velocity ż, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="sensor_drift[10]" valueReference="3709" description="Drift rate (channel unit per second) of the measured roll rate p, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="sensor_drift[11]" valueReference="3710" description="Drift rate (channel unit per second) of the measured pitch rate q, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="sensor_drift[12]" valueReference="3711" description="Drift rate (channel unit per second) of the measured yaw rate r, counted from sensor_t0[i]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="sensor_t0[1]" valueReference="3800" description="Onset time of the bias, sine and drift faults on the measured x position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="sensor_t0[2]" valueReference="3801" description="Onset time of the bias, sine and drift faults on the measured y position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="sensor_t0[3]" valueReference="3802" description="Onset time of the bias, sine and drift faults on the measured altitude z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="sensor_t0[4]" valueReference="3803" description="Onset time of the bias, sine and drift faults on the measured roll angle φ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="sensor_t0[5]" valueReference="3804" description="Onset time of the bias, sine and drift faults on the measured pitch angle θ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="sensor_t0[6]" valueReference="3805" description="Onset time of the bias, sine and drift faults on the measured yaw angle ψ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="sensor_t0[7]" valueReference="3806" description="Onset time of the bias, sine and drift faults on the measured velocity ẋ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="sensor_t0[8]" valueReference="3807" description="Onset time of the bias, sine and drift faults on the measured velocity ẏ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="sensor_t0[9]" valueReference="3808" description="Onset time of the bias, sine and drift faults on the measured vertical velocity ż" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="sensor_t0[10]" valueReference="3809" description="Onset time of the bias, sine and drift faults on the measured roll rate p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="sensor_t0[11]" valueReference="3810" description="Onset time of the bias, sine and drift faults on the measured pitch rate q" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="sensor_t0[12]" valueReference="3811" description="Onset time of the bias, sine and drift faults on the measured yaw rate r" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="noise_std[1]" valueReference="3900" description="Standard deviation of the white noise on the measured x position (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="noise_std[2]" valueReference="3901" description="Standard deviation of the white noise on the measured y position (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="noise_std[3]" valueReference="3902" description="Standard deviation of the white noise on the measured altitude z (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="noise_std[4]" valueReference="3903" description="Standard deviation of the white noise on the measured roll angle φ (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="noise_std[5]" valueReference="3904" description="Standard deviation of the white noise on the measured pitch angle θ (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="noise_std[6]" valueReference="3905" description="Standard deviation of the white noise on the measured yaw angle ψ (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="noise_std[7]" valueReference="3906" description="Standard deviation of the white noise on the measured velocity ẋ (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="noise_std[8]" valueReference="3907" description="Standard deviation of the white noise on the measured velocity ẏ (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="noise_std[9]" valueReference="3908" description="Standard deviation of the white noise on the measured vertical velocity ż (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="noise_std[10]" valueReference="3909" description="Standard deviation of the white noise on the measured roll rate p (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="noise_std[11]" valueReference="3910" description="Standard deviation of the white noise on the measured pitch rate q (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="noise_std[12]" valueReference="3911" description="Standard deviation of the white noise on the measured yaw rate r (seeded by noise_seed; a pure function of the seed and the sample index)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="noise_seed" valueReference="4000" description="Seed of the measurement noise and of the gusts (two independent streams)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="wind[1]" valueReference="4100" description="Constant wind force along the world x axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="wind[2]" valueReference="4101" description="Constant wind force along the world y axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="wind[3]" valueReference="4102" description="Constant wind force along the world z axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="gust_std[1]" valueReference="4200" description="Standard deviation of the first-order (Dryden-like) gust force along the world x axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="gust_std[2]" valueReference="4201" description="Standard deviation of the first-order (Dryden-like) gust force along the world y axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="gust_std[3]" valueReference="4202" description="Standard deviation of the first-order (Dryden-like) gust force along the world z axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="gust_tau" valueReference="4300" description="Correlation time of the gusts (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181 182 183 184 185 186"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
