<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WingRockPlant" guid="{6f1c2a4e-9b3d-4e57-8a21-863852bb5386}" description="Nayfeh-Elzebda wing-rock roll dynamics: phi&apos; = p, p&apos; = f(phi, p) + u + Ad*cos(omega_d*t) + d_ext" author="the wingrock-fmu developers" version="0.1.0" copyright="Copyright (c) the wingrock-fmu developers" license="MIT OR Apache-2.0" generationTool="wingrock-fmu fmi-layer 0.1.0" generationDateAndTime="2026-12-14T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="WingRockPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WingRockPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <Category name="logStatusWarning" description="Messages returned with status fmi2Warning"/>
    <Category name="logStatusError" description="Messages returned with status fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages returned with status fmi2Fatal (always logged)"/>
    <Category name="logAll" description="All messages, including call traces"/>
    <Category name="logEvents" description="State-machine transitions and step results"/>
    <Category name="logStatusDiscard" description="Messages returned with status fmi2Discard"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" tolerance="1e-9" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="phi" valueReference="0" description="Roll angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="p" valueReference="1" description="Roll rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="f" valueReference="2" description="Aerodynamic roll acceleration f(phi, p), without control and disturbance" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u" valueReference="10" description="Control input (roll acceleration); held over the step (FMI 2.0: or ramped at the rate fmi2SetRealInputDerivatives set)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="d_ext" valueReference="11" description="External disturbance (roll acceleration) added to Ad*cos(omega_d*t); held or extrapolated like u" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="der(phi)" valueReference="3" description="Roll rate as the derivative of phi (Model Exchange state derivative)" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" derivative="2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="der(p)" valueReference="4" description="Roll acceleration f(phi, p) + u + Ad*cos(omega_d*t) + d_ext" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="3"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="margin_phi" valueReference="6" description="Event indicator (Model Exchange): 1e4 - |phi|, zero where the admissible region ends" causality="local" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="margin_p" valueReference="7" description="Event indicator (Model Exchange): 1e4 - |p|, zero where the admissible region ends" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="alpha" valueReference="20" description="Angle of attack: 15, 21.5, 25 are table rows, linear in between; must lie in [15, 25] unless custom_coefficients (then ignored)" causality="parameter" variability="fixed">
      <Real unit="deg" start="25"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="custom_coefficients" valueReference="21" description="Use a1..a5 instead of the alpha table" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="a1" valueReference="22" description="Aerodynamic coefficient a1 (omega^2 = -C*a1, the term in phi), if custom_coefficients" causality="parameter" variability="fixed">
      <Real start="-0.05686"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="a2" valueReference="23" description="Aerodynamic coefficient a2 (mu1 = C*a2 - D, the term in p), if custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s" start="0.03254"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="a3" valueReference="24" description="Aerodynamic coefficient a3 (b1 = C*a3, the term in p^3), if custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s3/rad2" start="0.07334"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="a4" valueReference="25" description="Aerodynamic coefficient a4 (mu2 = C*a4, the term in phi^2*p), if custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s/rad2" start="-0.3597"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="a5" valueReference="26" description="Aerodynamic coefficient a5 (b2 = C*a5, the term in phi*p^2), if custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s2/rad2" start="1.4681"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="C" valueReference="27" description="Scale C of the aerodynamic coefficients, C = rho*U^2*S*b/(2*Ixx)" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="0.354"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="D" valueReference="28" description="Damping D in mu1 = C*a2 - D" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="Ad" valueReference="29" description="Amplitude of the disturbance Ad*cos(omega_d*t), a roll acceleration" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="omega_d" valueReference="30" description="Disturbance frequency" causality="parameter" variability="tunable">
      <Real unit="rad/s" displayUnit="deg/s" min="-10000" max="10000" start="10"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="phi0" valueReference="31" description="Initial roll angle" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="-10000" max="10000" start="0.2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="p0" valueReference="32" description="Initial roll rate" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" min="-10000" max="10000" start="0.05"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="3" dependencies="3"/>
      <Unknown index="4" dependencies="2 3"/>
    </Outputs>
    <Derivatives>
      <Unknown index="7" dependencies="3"/>
      <Unknown index="8" dependencies="2 3 5 6"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="22"/>
      <Unknown index="3" dependencies="23"/>
      <Unknown index="4" dependencies="11 12 13 14 15 16 17 18 19 22 23"/>
      <Unknown index="7" dependencies="23"/>
      <Unknown index="8" dependencies="5 6 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
