<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's UniformGridVolumeRepresentation (every property of the "Volume" type:
         LookupTable, ScalarOpacityFunction, Shade, UseCropping, ...) drawn by
         vtkFusionVolumeMapper, plus the second model's transfer functions. -->
    <RepresentationProxy name="FusionVolumeRepresentation"
                         class="vtkFusionVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation
        long_help="Fused volume rendering of InformationFusion's output (SPEC section 8): each sample classifies model A and model B with their own transfer functions and mixes them by the fusion weight."
        short_help="Volume rendering of two fused models.">
        The "Fusion Volume" representation type of image data: a ray caster that, at
        each sample, interpolates model A, model B and the fusion weight w (the Source
        array, 0 = A, 1 = B) trilinearly, classifies A with the representation's
        LookupTable and ScalarOpacityFunction and B with LookupTableB and
        ScalarOpacityFunctionB, mixes (1-w) A + w B and composites front to back.
        Colour by A's array (e.g. ColorBy(rep, ('POINTS', 'CT'))) so that A's own transfer
        functions are the ones used; like the "Volume" type, nothing is drawn until a
        colour array is chosen. Shading (Shade, Ambient, Diffuse, Specular,
        SpecularPower) and cropping (UseCropping with CroppingOrigin and CroppingScale:
        only the box's inside is drawn) are the "Volume" type's properties. Interactive
        renders (a mouse drag) use the FusionInteractive* settings. In Python:
        rep.SetRepresentationType('Fusion Volume');
        rep.LookupTableB = GetColorTransferFunction('MR_T1');
        rep.ScalarOpacityFunctionB = GetOpacityTransferFunction('MR_T1').
      </Documentation>

      <StringVectorProperty name="FusionArrayA" command="SetArrayNameA"
        number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Point array of model A. Empty (default): the input's field data
          string ArrayA, which InformationFusion writes, so nothing needs setting on its
          output.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FusionArrayB" command="SetArrayNameB"
        number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Point array of model B. Empty (default): the input's field data
          string ArrayB, which InformationFusion writes.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FusionWeightArray" command="SetWeightArrayName"
        number_of_elements="1" default_values="Source" panel_visibility="advanced">
        <Documentation>Point array of the fusion weight w: 0 shows A, 1 shows B, values
          between mix the two classified models (default Source, InformationFusion's
          choice per voxel). An empty value means Source.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="FusionColorMode" command="SetColorMode"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Transfer Functions"/>
          <Entry value="1" text="Red-Green"/>
          <Entry value="2" text="Grey"/>
        </EnumerationDomain>
        <Documentation>Where each model's colour comes from. Transfer Functions (default):
          A's from LookupTable, B's from LookupTableB. Red-Green: A in a red scale and B
          in a green scale of the intensity over each colour transfer function's range
          (the thesis's figures). Grey: both in a grey scale. Opacity always comes from
          ScalarOpacityFunction (A) and ScalarOpacityFunctionB (B).</Documentation>
      </IntVectorProperty>

      <ProxyProperty name="LookupTableB" command="SetLookupTableB">
        <ProxyGroupDomain name="groups">
          <Group name="transfer_functions"/>
        </ProxyGroupDomain>
        <Documentation>Colour transfer function of model B (component 1 of the volume
          property), usually ParaView's one for B's array:
          rep.LookupTableB = GetColorTransferFunction('MR_T1'), the one the colour map
          editor edits while colouring by MR_T1. ParaView rescales only the colouring
          array's transfer function to the data, so rescale this one yourself
          (RescaleTransferFunction) when it was never used for colouring. Unset: a grey
          ramp from black at B's minimum to white at its maximum.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunctionB" command="SetScalarOpacityFunctionB">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>Opacity transfer function of model B, usually
          GetOpacityTransferFunction('MR_T1'). Its unit distance is the representation's
          ScalarOpacityUnitDistance, as for A. Unset: opacity rising linearly from 0 at
          B's minimum to 1 at its maximum.</Documentation>
      </ProxyProperty>

      <DoubleVectorProperty name="FusionSampleDistance" command="SetSampleDistance"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Distance between samples along a ray, in world units (mm for
          medical images). 0 (default): half the smallest voxel spacing. The opacity is
          corrected for the distance, so it changes the smoothness, not the
          brightness.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionImageSampleDistance" command="SetImageSampleDistance"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16"/>
        <Documentation>One ray per N x N screen pixels in still renders (1, default:
          every pixel); the image is stretched to the volume's screen
          rectangle.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionInteractiveImageSampleDistance"
        command="SetInteractiveImageSampleDistance" number_of_elements="1" default_values="2"
        panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16"/>
        <Documentation>One ray per N x N pixels during interactive renders (a mouse drag
          in the view), default 2, so the view follows the mouse; the still render at
          the end uses FusionImageSampleDistance.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FusionInteractiveSampleDistanceFactor"
        command="SetInteractiveSampleDistanceFactor" number_of_elements="1" default_values="2"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="16"/>
        <Documentation>During interactive renders the ray step is this many times the
          still one (1 to 16, default 2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FusionInteractiveUpdateRateThreshold"
        command="SetInteractiveUpdateRateThreshold" number_of_elements="1" default_values="1"
        panel_visibility="advanced">
        <Documentation>A render is interactive when the render window's desired update
          rate exceeds this many frames per second. ParaView asks 5 for interactive and
          0.002 for still renders, so the default 1 separates them.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionForceInteractive" command="SetForceInteractive"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Render every frame with the interactive settings (a coarse preview
          of a large volume). Default off.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionJittering" command="SetJittering"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Start each ray a pixel-hashed fraction of a sample step late (default
          on), so that the regular sample lattice draws no rings on sharp surfaces. The
          offsets are fixed per pixel: the image does not flicker and is the same for any
          number of threads. Off samples exactly where VTK's CPU ray caster does.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionNumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>Threads of the ray caster; 0 (default): INFOFUSION_NUM_THREADS or
          the number of cores. The image is identical for any number.</Documentation>
      </IntVectorProperty>

      <IdTypeVectorProperty name="FusionLastRayCount" command="GetLastRayCount"
        information_only="1">
        <Documentation>Rays the last render cast (the screen pixels the volume covers,
          divided by the image sample distance squared).</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="FusionLastHitRayCount" command="GetLastHitRayCount"
        information_only="1">
        <Documentation>Of the last render's rays, those that met this process's (cropped)
          data: in distributed rendering, this rank's piece.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="FusionLastRayCastSeconds" command="GetLastRayCastSeconds"
        information_only="1">
        <Documentation>Seconds the last render spent casting rays.</Documentation>
      </DoubleVectorProperty>
    </RepresentationProxy>

    <!-- Adds "Fusion Volume" to the representation types of image data. -->
    <Extension name="UniformGridRepresentation">
      <Documentation>Adds the Fusion Volume representation type to image
        data.</Documentation>
      <RepresentationType subproxy="FusionVolumeRepresentation" text="Fusion Volume"/>
      <SubProxy>
        <Proxy name="FusionVolumeRepresentation" proxygroup="representations"
          proxyname="FusionVolumeRepresentation"/>
        <!-- One LookupTable, Shade, UseCropping, ... for "Volume" and "Fusion Volume". -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Fusion Volume">
            <Property name="FusionColorMode"/>
            <Property name="LookupTableB"/>
            <Property name="ScalarOpacityFunctionB"/>
            <Property name="FusionArrayA"/>
            <Property name="FusionArrayB"/>
            <Property name="FusionWeightArray"/>
            <Property name="FusionSampleDistance"/>
            <Property name="FusionImageSampleDistance"/>
            <Property name="FusionInteractiveImageSampleDistance"/>
            <Property name="FusionInteractiveSampleDistanceFactor"/>
            <Property name="FusionInteractiveUpdateRateThreshold"/>
            <Property name="FusionForceInteractive"/>
            <Property name="FusionJittering"/>
            <Property name="FusionNumberOfThreads"/>
            <Property name="FusionLastRayCount"/>
            <Property name="FusionLastHitRayCount"/>
            <Property name="FusionLastRayCastSeconds"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Fusion Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
