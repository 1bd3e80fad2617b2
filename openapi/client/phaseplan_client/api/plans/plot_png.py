from http import HTTPStatus
from io import BytesIO
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.plot_png_kind import PlotPngKind
from ...models.plot_png_method_type_0 import PlotPngMethodType0
from ...models.problem_details import ProblemDetails
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    plan_id: str,
    *,
    kind: PlotPngKind | Unset = PlotPngKind.TIME,
    method: None | PlotPngMethodType0 | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_kind: str | Unset = UNSET
    if not isinstance(kind, Unset):
        json_kind = kind.value

    params["kind"] = json_kind

    json_method: None | str | Unset
    if isinstance(method, Unset):
        json_method = UNSET
    elif isinstance(method, PlotPngMethodType0):
        json_method = method.value
    else:
        json_method = method
    params["method"] = json_method

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/plans/{plan_id}/plot.png".format(
            plan_id=quote(str(plan_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> File | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

        return response_200

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

    if response.status_code == 405:
        response_405 = ProblemDetails.from_dict(response.json())

        return response_405

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[File | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    kind: PlotPngKind | Unset = PlotPngKind.TIME,
    method: None | PlotPngMethodType0 | Unset = UNSET,
) -> Response[File | ProblemDetails]:
    """Plot Png

     q, q̇, q̈ (τ with dynamics) against time (``kind=time``) or the paper's
    Fig. III.1 phase planes with the switching points (``kind=phase``), every ok
    method overlaid, or only ``method``'s plan.

    Args:
        plan_id (str):
        kind (PlotPngKind | Unset):  Default: PlotPngKind.TIME.
        method (None | PlotPngMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | ProblemDetails]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        kind=kind,
        method=method,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    kind: PlotPngKind | Unset = PlotPngKind.TIME,
    method: None | PlotPngMethodType0 | Unset = UNSET,
) -> File | ProblemDetails | None:
    """Plot Png

     q, q̇, q̈ (τ with dynamics) against time (``kind=time``) or the paper's
    Fig. III.1 phase planes with the switching points (``kind=phase``), every ok
    method overlaid, or only ``method``'s plan.

    Args:
        plan_id (str):
        kind (PlotPngKind | Unset):  Default: PlotPngKind.TIME.
        method (None | PlotPngMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | ProblemDetails
    """

    return sync_detailed(
        plan_id=plan_id,
        client=client,
        kind=kind,
        method=method,
    ).parsed


async def asyncio_detailed(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    kind: PlotPngKind | Unset = PlotPngKind.TIME,
    method: None | PlotPngMethodType0 | Unset = UNSET,
) -> Response[File | ProblemDetails]:
    """Plot Png

     q, q̇, q̈ (τ with dynamics) against time (``kind=time``) or the paper's
    Fig. III.1 phase planes with the switching points (``kind=phase``), every ok
    method overlaid, or only ``method``'s plan.

    Args:
        plan_id (str):
        kind (PlotPngKind | Unset):  Default: PlotPngKind.TIME.
        method (None | PlotPngMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | ProblemDetails]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        kind=kind,
        method=method,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    kind: PlotPngKind | Unset = PlotPngKind.TIME,
    method: None | PlotPngMethodType0 | Unset = UNSET,
) -> File | ProblemDetails | None:
    """Plot Png

     q, q̇, q̈ (τ with dynamics) against time (``kind=time``) or the paper's
    Fig. III.1 phase planes with the switching points (``kind=phase``), every ok
    method overlaid, or only ``method``'s plan.

    Args:
        plan_id (str):
        kind (PlotPngKind | Unset):  Default: PlotPngKind.TIME.
        method (None | PlotPngMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | ProblemDetails
    """

    return (
        await asyncio_detailed(
            plan_id=plan_id,
            client=client,
            kind=kind,
            method=method,
        )
    ).parsed
