<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WingRockPlant" instantiationToken="{6f1c2a4e-9b3d-4e57-8a21-863852bb5386}" description="Nayfeh-Elzebda wing-rock roll dynamics: phi&apos; = p, p&apos; = f(phi, p) + u + Ad*cos(omega_d*t) + d_ext" author="the wingrock-fmu developers" version="0.1.0" copyright="Copyright (c) the wingrock-fmu developers" license="MIT OR Apache-2.0" generationTool="wingrock-fmu fmi-layer 0.1.0" generationDateAndTime="2026-12-14T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="WingRockPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="WingRockPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="s3/rad2">
      <BaseUnit s="3" rad="-2"/>
    </Unit>
    <Unit name="s/rad2">
      <BaseUnit s="1" rad="-2"/>
    </Unit>
    <Unit name="s2/rad2">
      <BaseUnit s="2" rad="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages returned with status fmi3Warning"/>
    <Category name="logStatusError" description="Messages returned with status fmi3Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages returned with status fmi3Fatal (always logged)"/>
    <Category name="logAll" description="All messages, including call traces"/>
    <Category name="logEvents" description="State-machine transitions and step results"/>
    <Category name="logStatusDiscard" description="Messages returned with status fmi3Discard"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" tolerance="1e-9" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="phi" valueReference="0" description="Roll angle" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="p" valueReference="1" description="Roll rate" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="f" valueReference="2" description="Aerodynamic roll acceleration f(phi, p), without control and disturbance" causality="output" variability="continuous" unit="rad/s2"/>
    <Float64 name="u" valueReference="10" description="Control input (roll acceleration); held over the step (FMI 2.0: or ramped at the rate fmi2SetRealInputDerivatives set)" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="d_ext" valueReference="11" description="External disturbance (roll acceleration) added to Ad*cos(omega_d*t); held or extrapolated like u" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="der(phi)" valueReference="3" description="Roll rate as the derivative of phi (Model Exchange state derivative)" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s" derivative="0"/>
    <Float64 name="der(p)" valueReference="4" description="Roll acceleration f(phi, p) + u + Ad*cos(omega_d*t) + d_ext" causality="local" variability="continuous" unit="rad/s2" derivative="1"/>
    <Float64 name="margin_phi" valueReference="6" description="Event indicator (Model Exchange): 1e4 - |phi|, zero where the admissible region ends" causality="local" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="margin_p" valueReference="7" description="Event indicator (Model Exchange): 1e4 - |p|, zero where the admissible region ends" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="alpha" valueReference="20" description="Angle of attack: 15, 21.5, 25 are table rows, linear in between; must lie in [15, 25] unless custom_coefficients (then ignored)" causality="parameter" variability="fixed" unit="deg" start="25"/>
    <Boolean name="custom_coefficients" valueReference="21" description="Use a1..a5 instead of the alpha table" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="a1" valueReference="22" description="Aerodynamic coefficient a1 (omega^2 = -C*a1, the term in phi), if custom_coefficients" causality="parameter" variability="fixed" start="-0.05686"/>
    <Float64 name="a2" valueReference="23" description="Aerodynamic coefficient a2 (mu1 = C*a2 - D, the term in p), if custom_coefficients" causality="parameter" variability="fixed" unit="s" start="0.03254"/>
    <Float64 name="a3" valueReference="24" description="Aerodynamic coefficient a3 (b1 = C*a3, the term in p^3), if custom_coefficients" causality="parameter" variability="fixed" unit="s3/rad2" start="0.07334"/>
    <Float64 name="a4" valueReference="25" description="Aerodynamic coefficient a4 (mu2 = C*a4, the term in phi^2*p), if custom_coefficients" causality="parameter" variability="fixed" unit="s/rad2" start="-0.3597"/>
    <Float64 name="a5" valueReference="26" description="Aerodynamic coefficient a5 (b2 = C*a5, the term in phi*p^2), if custom_coefficients" causality="parameter" variability="fixed" unit="s2/rad2" start="1.4681"/>
    <Float64 name="C" valueReference="27" description="Scale C of the aerodynamic coefficients, C = rho*U^2*S*b/(2*Ixx)" causality="parameter" variability="fixed" unit="1/s2" start="0.354"/>
    <Float64 name="D" valueReference="28" description="Damping D in mu1 = C*a2 - D" causality="parameter" variability="fixed" unit="1/s" start="0.001"/>
    <Float64 name="Ad" valueReference="29" description="Amplitude of the disturbance Ad*cos(omega_d*t), a roll acceleration" causality="parameter" variability="tunable" unit="rad/s2" start="1"/>
    <Float64 name="omega_d" valueReference="30" description="Disturbance frequency" causality="parameter" variability="tunable" unit="rad/s" displayUnit="deg/s" min="-10000" max="10000" start="10"/>
    <Float64 name="phi0" valueReference="31" description="Initial roll angle" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="-10000" max="10000" start="0.2"/>
    <Float64 name="p0" valueReference="32" description="Initial roll rate" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="-10000" max="10000" start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="0 31"/>
    <Output valueReference="1" dependencies="1 32"/>
    <Output valueReference="2" dependencies="0 1 20 21 22 23 24 25 26 27 28 31 32"/>
    <ContinuousStateDerivative valueReference="3" dependencies="1 32"/>
    <ContinuousStateDerivative valueReference="4" dependencies="0 1 5 10 11 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
    <InitialUnknown valueReference="0" dependencies="31"/>
    <InitialUnknown valueReference="1" dependencies="32"/>
    <InitialUnknown valueReference="2" dependencies="20 21 22 23 24 25 26 27 28 31 32"/>
    <InitialUnknown valueReference="3" dependencies="32"/>
    <InitialUnknown valueReference="4" dependencies="5 10 11 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
    <EventIndicator valueReference="6"/>
    <EventIndicator valueReference="7"/>
  </ModelStructure>
</fmiModelDescription>
