<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WingRockController" guid="{6f1c2a4e-9b3d-4e57-8a22-a35e5e65a20f}" description="Moving-fuzzy sliding-mode controller for wing rock (SMC and adaptive fuzzy SMC baselines)" author="the wingrock-fmu developers" version="0.1.0" copyright="Copyright (c) the wingrock-fmu developers" license="MIT OR Apache-2.0" generationTool="wingrock-fmu fmi-layer 0.1.0" generationDateAndTime="2026-12-14T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="WingRockController" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WingRockController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
  <TypeDefinitions>
    <SimpleType name="Algorithm" description="Control law of WingRockController">
      <Enumeration>
        <Item name="mfsmc" value="1" description="Moving-fuzzy SMC (adapted theta, centres, widths; adaptive PI)"/>
        <Item name="afsmc" value="2" description="Adaptive fuzzy SMC with fixed membership functions"/>
        <Item name="smc" value="3" description="Classical SMC with the true model"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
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
    <ScalarVariable name="phi" valueReference="0" description="Measured roll angle (from the plant)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="p" valueReference="1" description="Measured roll rate (from the plant)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="phi_ref" valueReference="2" description="External reference roll angle (if external_reference)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="p_ref" valueReference="3" description="External reference roll rate (if external_reference)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="pdot_ref" valueReference="4" description="External reference roll acceleration (if external_reference)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="u" valueReference="10" description="Control input to the plant (roll acceleration)" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="s" valueReference="11" description="Sliding surface s = k1*e2 + k2*e1" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="e1" valueReference="12" description="Roll angle error phi - phi_d" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="e2" valueReference="13" description="Roll rate error p - p_d" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="f_hat" valueReference="14" description="Estimate of f(phi, p): fuzzy output, or the model for smc" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="kp" valueReference="15" description="Adaptive proportional gain of u_PI" causality="output" variability="discrete">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="ki" valueReference="16" description="Adaptive integral gain of u_PI" causality="output" variability="discrete">
      <Real unit="1/s2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="theta[1]" valueReference="20" description="Fuzzy consequent of rule (1,1) (set j1 of phi, set j2 of p)" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="theta[2]" valueReference="21" description="Fuzzy consequent of rule (1,2) (set j1 of phi, set j2 of p)" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="theta[3]" valueReference="22" description="Fuzzy consequent of rule (2,1) (set j1 of phi, set j2 of p)" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="theta[4]" valueReference="23" description="Fuzzy consequent of rule (2,2) (set j1 of phi, set j2 of p)" causality="output" variability="discrete">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="c[1,1]" valueReference="24" description="Adapted centre of set 1 of phi" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="c[1,2]" valueReference="25" description="Adapted centre of set 2 of phi" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="c[2,1]" valueReference="26" description="Adapted centre of set 1 of p" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="c[2,2]" valueReference="27" description="Adapted centre of set 2 of p" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="sigma[1,1]" valueReference="28" description="Adapted width of set 1 of phi" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="sigma[1,2]" valueReference="29" description="Adapted width of set 2 of phi" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="sigma[2,1]" valueReference="30" description="Adapted width of set 1 of p" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="sigma[2,2]" valueReference="31" description="Adapted width of set 2 of p" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="algorithm" valueReference="100" description="Control law" causality="parameter" variability="fixed">
      <Enumeration declaredType="Algorithm" start="1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="k1" valueReference="101" description="Surface gain on e2 (k1 &gt; 0)" causality="parameter" variability="tunable">
      <Real min="5e-324" start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="k2" valueReference="102" description="Surface gain on e1 (k2 &gt; 0)" causality="parameter" variability="tunable">
      <Real unit="1/s" min="5e-324" start="60"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="gamma_f" valueReference="103" description="Adaptation gain of theta" causality="parameter" variability="tunable">
      <Real min="0" start="10"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="gamma_c" valueReference="104" description="Adaptation gain of the centres" causality="parameter" variability="tunable">
      <Real min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="gamma_sigma" valueReference="105" description="Adaptation gain of the widths" causality="parameter" variability="tunable">
      <Real min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="gamma_pi" valueReference="106" description="Adaptation gain of kp and ki" causality="parameter" variability="tunable">
      <Real min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="M_f" valueReference="107" description="Projection bound on the norm of theta" causality="parameter" variability="fixed">
      <Real unit="rad/s2" min="5e-324" start="10"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="M_c" valueReference="108" description="Projection bound on the centres" causality="parameter" variability="fixed">
      <Real min="5e-324" start="5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="sigma_min" valueReference="109" description="Lower bound of the widths" causality="parameter" variability="fixed">
      <Real min="5e-324" start="0.05"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="sigma_max" valueReference="110" description="Upper bound of the widths" causality="parameter" variability="fixed">
      <Real min="5e-324" start="10"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="c0[1,1]" valueReference="111" description="Initial centre of set 1 of phi" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="-1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="c0[1,2]" valueReference="112" description="Initial centre of set 2 of phi" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="c0[2,1]" valueReference="113" description="Initial centre of set 1 of p" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="-1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="c0[2,2]" valueReference="114" description="Initial centre of set 2 of p" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="sigma0[1,1]" valueReference="115" description="Initial width of set 1 of phi" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="5e-324" start="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="sigma0[1,2]" valueReference="116" description="Initial width of set 2 of phi" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="5e-324" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="sigma0[2,1]" valueReference="117" description="Initial width of set 1 of p" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" min="5e-324" start="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="sigma0[2,2]" valueReference="118" description="Initial width of set 2 of p" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" min="5e-324" start="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="kp0" valueReference="119" description="Initial kp" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="ki0" valueReference="120" description="Initial ki" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="K" valueReference="121" description="Linear reaching gain of smc and afsmc" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="eta" valueReference="122" description="Switching gain of smc and afsmc" causality="parameter" variability="tunable">
      <Real unit="rad/s2" min="0" start="1.5"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="Phi" valueReference="123" description="Boundary layer of sat(s/Phi); 0 = sign(s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="u_max" valueReference="124" description="Actuator limit on |u|; 0 = none" causality="parameter" variability="tunable">
      <Real unit="rad/s2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="external_reference" valueReference="125" description="Track phi_ref, p_ref, pdot_ref instead of the internal sine" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="ref_amplitude" valueReference="126" description="Internal reference amplitude A of A*sin(Omega*t + psi)" causality="parameter" variability="tunable">
      <Real unit="rad" displayUnit="deg" start="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="ref_omega" valueReference="127" description="Internal reference frequency Omega" causality="parameter" variability="tunable">
      <Real unit="rad/s" displayUnit="deg/s" start="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="ref_phase" valueReference="128" description="Internal reference phase psi" causality="parameter" variability="tunable">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="model_alpha" valueReference="129" description="smc model: Angle of attack: 15, 21.5, 25 are table rows, linear in between; must lie in [15, 25] unless model_custom_coefficients (then ignored)" causality="parameter" variability="fixed">
      <Real unit="deg" start="25"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="model_custom_coefficients" valueReference="130" description="smc model: Use model_a1..model_a5 instead of the alpha table" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="model_a1" valueReference="131" description="smc model: Aerodynamic coefficient a1 (omega^2 = -C*a1, the term in phi), if model_custom_coefficients" causality="parameter" variability="fixed">
      <Real start="-0.05686"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="model_a2" valueReference="132" description="smc model: Aerodynamic coefficient a2 (mu1 = C*a2 - D, the term in p), if model_custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s" start="0.03254"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="model_a3" valueReference="133" description="smc model: Aerodynamic coefficient a3 (b1 = C*a3, the term in p^3), if model_custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s3/rad2" start="0.07334"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="model_a4" valueReference="134" description="smc model: Aerodynamic coefficient a4 (mu2 = C*a4, the term in phi^2*p), if model_custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s/rad2" start="-0.3597"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="model_a5" valueReference="135" description="smc model: Aerodynamic coefficient a5 (b2 = C*a5, the term in phi*p^2), if model_custom_coefficients" causality="parameter" variability="fixed">
      <Real unit="s2/rad2" start="1.4681"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="model_C" valueReference="136" description="smc model: Scale C of the aerodynamic coefficients, C = rho*U^2*S*b/(2*Ixx)" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="0.354"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="model_D" valueReference="137" description="smc model: Damping D in mu1 = C*a2 - D" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="sample_period" valueReference="200" description="Model Exchange only: period of the time events at which the controller samples its inputs and holds u (&gt; 0, finite)" causality="parameter" variability="fixed">
      <Real unit="s" min="5e-324" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="2 3 4 5 6"/>
      <Unknown index="8" dependencies="2 3 4 5"/>
      <Unknown index="9" dependencies="2 4"/>
      <Unknown index="10" dependencies="3 5"/>
      <Unknown index="11" dependencies="2 3"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="2 3 4 5 6 26 27 28 45 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63"/>
      <Unknown index="8" dependencies="2 3 4 5 27 28 51 52 53 54"/>
      <Unknown index="9" dependencies="2 4 51 52 53 54"/>
      <Unknown index="10" dependencies="3 5 51 52 53 54"/>
      <Unknown index="11" dependencies="2 3 26 55 56 57 58 59 60 61 62 63"/>
      <Unknown index="12" dependencies="45"/>
      <Unknown index="13" dependencies="46"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies="37"/>
      <Unknown index="19" dependencies="38"/>
      <Unknown index="20" dependencies="39"/>
      <Unknown index="21" dependencies="40"/>
      <Unknown index="22" dependencies="41"/>
      <Unknown index="23" dependencies="42"/>
      <Unknown index="24" dependencies="43"/>
      <Unknown index="25" dependencies="44"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
