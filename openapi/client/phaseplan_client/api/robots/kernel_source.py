from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.kernel_source_format import KernelSourceFormat
from ...models.problem_details import ProblemDetails
from ...types import UNSET, Response, Unset


def _get_kwargs(
    name: str,
    *,
    format_: KernelSourceFormat | Unset = KernelSourceFormat.FLOAT64,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/robots/{name}/kernel.c".format(
            name=quote(str(name), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | str | None:
    if response.status_code == 200:
        response_200 = response.text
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
) -> Response[ProblemDetails | str]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    format_: KernelSourceFormat | Unset = KernelSourceFormat.FLOAT64,
) -> Response[ProblemDetails | str]:
    """Kernel Source

     Self-contained C (math.h, stdint.h, libm) exporting ``int
    phaseplan_torques(const double *q, const double *qd, const double *qdd, double
    *tau)``: the arm's joint forces by the paper's recurrence (0, or non-zero when
    a fixed-point range overflowed).

    Args:
        name (str):
        format_ (KernelSourceFormat | Unset): number format Default: KernelSourceFormat.FLOAT64.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | str]
    """

    kwargs = _get_kwargs(
        name=name,
        format_=format_,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    format_: KernelSourceFormat | Unset = KernelSourceFormat.FLOAT64,
) -> ProblemDetails | str | None:
    """Kernel Source

     Self-contained C (math.h, stdint.h, libm) exporting ``int
    phaseplan_torques(const double *q, const double *qd, const double *qdd, double
    *tau)``: the arm's joint forces by the paper's recurrence (0, or non-zero when
    a fixed-point range overflowed).

    Args:
        name (str):
        format_ (KernelSourceFormat | Unset): number format Default: KernelSourceFormat.FLOAT64.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | str
    """

    return sync_detailed(
        name=name,
        client=client,
        format_=format_,
    ).parsed


async def asyncio_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    format_: KernelSourceFormat | Unset = KernelSourceFormat.FLOAT64,
) -> Response[ProblemDetails | str]:
    """Kernel Source

     Self-contained C (math.h, stdint.h, libm) exporting ``int
    phaseplan_torques(const double *q, const double *qd, const double *qdd, double
    *tau)``: the arm's joint forces by the paper's recurrence (0, or non-zero when
    a fixed-point range overflowed).

    Args:
        name (str):
        format_ (KernelSourceFormat | Unset): number format Default: KernelSourceFormat.FLOAT64.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | str]
    """

    kwargs = _get_kwargs(
        name=name,
        format_=format_,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    format_: KernelSourceFormat | Unset = KernelSourceFormat.FLOAT64,
) -> ProblemDetails | str | None:
    """Kernel Source

     Self-contained C (math.h, stdint.h, libm) exporting ``int
    phaseplan_torques(const double *q, const double *qd, const double *qdd, double
    *tau)``: the arm's joint forces by the paper's recurrence (0, or non-zero when
    a fixed-point range overflowed).

    Args:
        name (str):
        format_ (KernelSourceFormat | Unset): number format Default: KernelSourceFormat.FLOAT64.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | str
    """

    return (
        await asyncio_detailed(
            name=name,
            client=client,
            format_=format_,
        )
    ).parsed
